# The simulated robot on a paper field: the same logical graph as launch_cfg/robot.yaml, with the
# simulated field standing in for both SICK lidars and both Ez-Wheel motors. engrais-sim composes
# this graph with its command-line overrides (field, algorithm, seed, lanes, start, output).
#   build/release/bin/engrais-host --graph launch_cfg/sim.yaml      (runs engrais1 with rgop)
graph:
  name: engrais-sim
  seed: 1
  clock: virtual
  duration: 1800.0  # seconds of simulated time at most; the run ends earlier when the FSM ends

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
  /nav/state: {type: engrais_msgs/msg/NavState, depth: 10}
  /nav/selection: {type: engrais_msgs/msg/RowSelection, depth: 10}
  /nav/mount_check: {type: engrais_msgs/msg/MountCheck, depth: 10}
  /nav/control_inputs: {type: engrais_msgs/msg/ControlInputs, depth: 10}
  /nav/lane_command: {type: engrais_msgs/msg/WheelCommand, depth: 10}
  # external: an operator's tool writes it (resume after a long link outage); nothing here does.
  /teleop/mode: {type: engrais_msgs/msg/DriveMode, durability: transient_local, depth: 1,
                 external: true}
  /sim/truth: {type: engrais_msgs/msg/Pose2DStamped, reliability: best_effort, depth: 10}
  /nav/corridor: {type: engrais_msgs/msg/CorridorCheck, reliability: best_effort, depth: 10}
  /diagnostics: {type: diagnostic_msgs/msg/DiagnosticArray, depth: 20}

components:
  - name: field
    type: engrais::SimulatedField
    parameters:
      field: engrais1
      # realistic: wheel slip, command noise and rounding, odometry rounding, the TiM's 2 cm
      # range noise and dropped returns (values and why in sim/README.md); perfect: none of them
      # but a 1 cm range noise. Any value of the profile can be overridden here (robot:
      # {slip_mean: 0.05}, lidars: {front: {noise_sigma: 0.01}}, mount_error: {offset: 0.02}).
      profile: realistic
      physics_rate: 200.0
      trajectory_rate: 20.0
      wheel_status_rate: 4.0  # the Ez-Wheel bridges' poll_period of 0.25 s in robot.yaml
      # The motor bridges stop the wheels once central's heartbeat has been silent for 0.5 s
      # (robot.yaml); without a heartbeat here, the wheels stop on silent commands instead.
      command_timeout: 0.5
      start: {x: 0.0, y: 0.0, yaw: 0.0}
      # The simulated lidars' true mounts. They may differ from the selector's (its own lidars:
      # block below), which is how a calibration is tested: the navigation believes its graph.
      lidars:
        front: {x: 0.50, y: 0.0, yaw: 0.0, frame_id: sick_front_link, beams: 360, range_min: 0.1, range_max: 4.0, rate: 40.0}
        back: {x: -0.50, y: 0.0, yaw: 3.141592653589793, frame_id: sick_back_link, beams: 360, range_min: 0.1, range_max: 4.0, rate: 40.0}
      timing_topics: [/front/lines, /back/lines]
      end_states: [End, Lost]
    remap: {front_scan: /front/scan, back_scan: /back/scan, wheel_command: /wheels/command,
            left_status: /wheels/left/status, right_status: /wheels/right/status,
            truth: /sim/truth, nav_state: /nav/state}

  - name: filter_front
    type: engrais::LidarFilter
    parameters:
      # The simulated lidars see only plants; the annulus drops returns from the robot itself.
      annulus: {r_min: 0.15, r_max: 4.0}
      combination: intersection
    remap: {scan: /front/scan, points: /front/points}
  - name: filter_back
    type: engrais::LidarFilter
    parameters:
      annulus: {r_min: 0.15, r_max: 4.0}
      combination: intersection
    remap: {scan: /back/scan, points: /back/points}

  - name: findlines_front
    type: engrais::Findlines
    parameters: {algorithm: rgop}
    remap: {points: /front/points, lines: /front/lines}
  - name: findlines_back
    type: engrais::Findlines
    parameters: {algorithm: rgop}
    remap: {points: /back/points, lines: /back/lines}

  # Anything in the corridor ahead (front lidar) or behind (back lidar) that is not a stem or a
  # row's plant (the rows' direction from the selection); the FSM stops for it (obstacle_stop
  # below). Mounts as the selector's.
  - name: obstacles
    type: engrais::ObstacleDetector
    parameters:
      lidars:
        front: {x: 0.50, y: 0.0, yaw: 0.0}
        back: {x: -0.50, y: 0.0, yaw: 3.141592653589793}
      corridor: {half_width: 0.40, body_end: 0.55, range: 1.5, stem_width: 0.09}
      diagnostics_period: 1.0  # each lidar's scan rate and corridor
    remap: {front_scan: /front/scan, back_scan: /back/scan, corridor: /nav/corridor,
            selection: /nav/selection}

  # Navigation, one period every 250 ms: the selector closes the period and publishes the rows,
  # the FSM asks the fuzzy controller for the wheels while it follows a lane and commands them.
  # Navigation: launch_cfg/robot.yaml carries the same parameters (tests/graphs checks it).
  - name: selector
    type: engrais::RowSelector
    parameters:
      period: 0.25
      lidars:
        front: {x: 0.50, y: 0.0, yaw: 0.0}
        back: {x: -0.50, y: 0.0, yaw: 3.141592653589793}
      use_points: true   # the filters' points: the FSM's row-end test and wheel clearance
      selector: {num_lines: 4, init_samples: 10, consistency_tolerance: 0.12,
                 consistency_angle: 0.15, refine_spacing: true, spacing_prior_weight: 200.0,
                 spacing_gate: 0.15, slip_tolerance: 0.25, jump_gate: 0.2, jump_angle: 0.2,
                 jump_relock_cycles: 3, hold_distance: 8.0}
      # The robot's own motion between periods (see the component's description): the lane
      # estimate crosses stretches without rows on it.
      odometry: wheel_status
      # Without line sets for this long the robot stands still (the FSM has stopped commanding,
      # the motor bridges stop without central): an outage's missing odometry is no motion.
      still_after_silence: 1.0
      estimator: {offset_noise: 0.01, angle_noise: 0.02, spin_noise: 0.03, row_scatter: 0.05,
                  min_offset_sigma: 0.01, min_angle_sigma: 0.01, gate: 13.8, max_rejects: 4}
    remap: {front_lines: /front/lines, back_lines: /back/lines, front_points: /front/points,
            back_points: /back/points, selection: /nav/selection, mount_check: /nav/mount_check,
            left_status: /wheels/left/status, right_status: /wheels/right/status}

  - name: fuzzy
    type: engrais::FuzzyController
    parameters: {max_speed: 0.22}
    remap: {inputs: /nav/control_inputs, command: /nav/lane_command}

  - name: fsm
    type: engrais::RowFsm
    parameters:
      lidar_silence_timeout: 0.5
      ratio_gain: 1.5    # lane ratio gain before the fuzzy controller (saturated)
      clearance: {enabled: true, near: 0.5, far: 1.8, band: 0.2, wheel_outer: 0.35, margin: 0.10,
                  max_shift: 0.03, gain: 0.3}
      fsm: {lanes: 5, end_of_row_band: 0.12, end_of_row_points: 3, slow_sigma: 0.04,
            stop_sigma: 0.08, lost_timeout: 30.0}
      # A longer silence of the line sets (central's link out) waits for the operator: an
      # automatic-mode command on /teleop/mode; shorter ones end by themselves.
      operator_resume_after: 15.0
      use_wheel_status: true  # the stop states end on the wheels' measured speeds
      # Stop for an obstacle in the direction of travel; go on once the corridor has been clear
      # for clear_time. One lidar's line sets silent for lidar_loss.timeout: go on with the other
      # at lidar_loss.speed. Below battery_min_percent (either wheel) stop.
      obstacle_stop: {enabled: true, clear_time: 2.0, confirm: 2}
      lidar_loss: {timeout: 0.5, speed: 0.5}
      battery_min_percent: 15.0
      diagnostics_period: 1.0  # navigation, lidars, battery (and on the robot heartbeat)
    remap: {selection: /nav/selection, control_inputs: /nav/control_inputs,
            lane_command: /nav/lane_command, resume: /teleop/mode,
            left_status: /wheels/left/status, right_status: /wheels/right/status,
            wheel_command: /wheels/command, state: /nav/state, corridor: /nav/corridor,
            front_lines: /front/lines, back_lines: /back/lines}
