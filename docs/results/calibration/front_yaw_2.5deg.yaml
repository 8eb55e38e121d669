# The simulated front lidar turned by 2.5 deg (0.04363 rad) from where the navigation believes it.
components:
  field:
    parameters:
      lidars: {front: {yaw: 0.04363}}
