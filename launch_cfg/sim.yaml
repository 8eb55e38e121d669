# The simulated robot on a paper field: the same logical graph as launch_cfg/robot.yaml, with the
# simulated field standing in for both SICK lidars and both Ez-Wheel motors. engrais-sim composes
# this graph with its command-line overrides (field, algorithm, seed, lanes, start, output).
#   build/release/bin/engrais-host --graph launch_cfg/sim.yaml      (runs engrais1 with rgop)
graph:
  name: engrais-sim
  seed: 1
  clock: virtual
  duration: 1800.0  # seconds of simulated time at most; the run ends earlier when the FSM ends

# The simulated robot is the real one: its lidars' mounts, track, wheels and body.
robot: {include: robot_description.yaml}

topics:
  /front/scan: {type: sensor_msgs/msg/LaserScan, reliability: best_effort, depth: 5}
  /back/scan: {type: sensor_msgs/msg/LaserScan, reliability: best_effort, depth: 5}
  /front/points: {type: engrais_msgs/msg/PointSet, reliability: best_effort, depth: 5}
  /back/points: {type: engrais_msgs/msg/PointSet, reliability: best_effort, depth: 5}
  /front/lines: {type: engrais_msgs/msg/LineSet, depth: 50}
  /back/lines: {type: engrais_msgs/msg/LineSet, depth: 50}
  /wheels/command: {type: engrais_msgs/msg/WheelCommand, depth: 10}
  /wheels/right/status: {type: engrais_msgs/msg/WheelStatus, reliability: best_effort, depth: 5}
  /wheels/left/status: {type: engrais_msgs/msg/WheelStatus, reliability: best_effort, depth: 5}
  # external: an operator's tool writes it (resume after a long link outage); nothing here does.
  /teleop/mode: {type: engrais_msgs/msg/DriveMode, durability: transient_local, depth: 1,
                 external: true}
  /sim/truth: {type: engrais_msgs/msg/Pose2DStamped, reliability: best_effort, depth: 10}
  /sim/world: {type: engrais_msgs/msg/SimWorld, durability: transient_local, depth: 1}
  /sim/true_pose: {type: engrais_msgs/msg/TruePose, depth: 10}
  /diagnostics: {type: diagnostic_msgs/msg/DiagnosticArray, depth: 20}

# Each component's ports that are not remapped are topics in its namespace (docs/graph-files.md,
# "Namespaces"): the field's and the referee's truth, world and true_pose are /sim/...; a lidar's
# filter and findlines read and write /front/... or /back/....
components:
  - name: field
    type: engrais::SimulatedField
    namespace: sim
    parameters:
      field: engrais1
      # realistic: wheel slip, command noise and rounding, odometry rounding, the TiM's 2 cm
      # range noise and dropped returns (values and why in sim/README.md); perfect: none of them
      # but a 1 cm range noise. Any value of the profile can be overridden here (robot:
      # {slip_mean: 0.05}, lidars: {front: {noise_sigma: 0.01}}, mount_error: {offset: 0.02}).
      profile: realistic
      physics_rate: 200.0
      wheel_status_rate: 4.0  # the Ez-Wheel bridges' poll_period of 0.25 s in robot.yaml
      # The motor bridges stop the wheels once central's heartbeat has been silent for 0.5 s
      # (robot.yaml); without a heartbeat here, the wheels stop on silent commands instead.
      command_timeout: 0.5
      start: {x: 0.0, y: 0.0, yaw: 0.0}
      # The simulated lidars: mounted and named as the robot section says, unless x, y, yaw or
      # frame_id are given here (true mounts other than those the navigation believes: how a
      # calibration is tested; or launch_cfg/overlays/mount_error.yaml).
      lidars:
        front: {beams: 360, range_min: 0.1, range_max: 4.0, rate: 40.0}
        back: {beams: 360, range_min: 0.1, range_max: 4.0, rate: 40.0}
    remap: {front_scan: /front/scan, back_scan: /back/scan, wheel_command: /wheels/command,
            left_status: /wheels/left/status, right_status: /wheels/right/status}

  # The referee, apart from the field it judges: scores every physics step's true pose (crushed
  # crops, lanes driven, in-lane MSE, obstacles touched), ends the run once navigation reaches an
  # end state and writes the run's files (engrais-sim sets output_dir, label and lanes).
  - name: referee
    type: engrais::SimReferee
    namespace: sim
    parameters:
      trajectory_rate: 20.0
      timing_topics: [/front/lines, /back/lines]
      end_states: [End, Lost]
    remap: {nav_state: /nav/state}

  - name: filter_front
    type: engrais::LidarFilter
    namespace: front
    parameters:
      # The simulated lidars see only plants; the annulus drops returns from the robot itself.
      annulus: {r_min: 0.15, r_max: 4.0}
      combination: intersection
  - name: filter_back
    type: engrais::LidarFilter
    namespace: back
    parameters:
      annulus: {r_min: 0.15, r_max: 4.0}
      combination: intersection

  - name: findlines_front
    type: engrais::Findlines
    namespace: front
    parameters: {algorithm: rgop}
  - name: findlines_back
    type: engrais::Findlines
    namespace: back
    parameters: {algorithm: rgop}

  # The navigation (obstacles, selector, fuzzy, fsm) and its /nav topics, shared with
  # launch_cfg/robot.yaml.
  - include: navigation.yaml
