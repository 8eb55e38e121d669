# The simulated back lidar 4 cm to the left of where the navigation believes it.
components:
  field:
    parameters:
      lidars: {back: {y: 0.04}}
