# The robot (docs/design/navigation.md, section 6), described once for every graph that runs it:
# launch_cfg/robot.yaml (the real one) and launch_cfg/sim.yaml (the simulated one) both say
# `robot: {include: robot_description.yaml}`. Each component that needs a value takes it from
# here unless its own block gives it (docs/graph-files.md, "The robot section").
robot:
  track: 0.55         # m, wheel centre to wheel centre (the teleoperation mixer, the simulation)
  wheel_radius: 0.22  # m
  wheel_width: 0.15   # m, the contact strip's width
  body: {length: 1.1, width: 0.4}  # m (the FSM's row-end test, the live view, the simulation)
  # Lidar mountings as in the URDF, in the robot frame (body centre; x forward, y left, yaw
  # counter-clockwise): +-0.50 m on the centre line, the back one facing backward. Their frame
  # ids are those the SICK drivers and the simulated lidars stamp their scans with.
  lidars:
    front: {frame_id: sick_front_link, x: 0.50, y: 0.0, yaw: 0.0}
    back: {frame_id: sick_back_link, x: -0.50, y: 0.0, yaw: 3.141592653589793}
