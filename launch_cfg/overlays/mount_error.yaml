# The simulated lidars' true mounts drawn from the run seed: each lidar's x and y uniform in
# +-3 cm, its yaw in +-3 deg (0.05236 rad); the navigation's graph is unchanged.
components:
  field:
    parameters:
      mount_error: {offset: 0.03, yaw: 0.05236}
