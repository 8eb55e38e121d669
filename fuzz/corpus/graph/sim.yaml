graph:
  name: engrais-sim
  seed: 1
  clock: virtual
  duration: 1800.0

topics:
  /front/scan: {type: sensor_msgs/msg/LaserScan, reliability: best_effort, depth: 5}
  /back/scan: {type: sensor_msgs/msg/LaserScan, reliability: best_effort, depth: 5}
  /front/points: {type: engrais_msgs/msg/PointSet, reliability: best_effort, depth: 5}
  /back/points: {type: engrais_msgs/msg/PointSet, reliability: best_effort, depth: 5}
  /front/lines: {type: engrais_msgs/msg/LineSet, depth: 50}
  /back/lines: {type: engrais_msgs/msg/LineSet, depth: 50}
  /wheels/command: {type: engrais_msgs/msg/WheelCommand, depth: 10}
  /nav/state: {type: engrais_msgs/msg/NavState, depth: 10}
  /nav/selection: {type: engrais_msgs/msg/RowSelection, depth: 10}
  /nav/control_inputs: {type: engrais_msgs/msg/ControlInputs, depth: 10}
  /nav/lane_command: {type: engrais_msgs/msg/WheelCommand, depth: 10}
  /nav/lane_shift: {type: engrais_msgs/msg/LaneShift, depth: 10}
  /sim/truth: {type: engrais_msgs/msg/Pose2DStamped, reliability: best_effort, depth: 10}

components:
  - name: field
    type: engrais::SimulatedField
    parameters:
      field: engrais1
      physics_rate: 200.0
      trajectory_rate: 20.0
      start: {x: 0.0, y: 0.0, yaw: 0.0}
      lidars:
        front: {x: 0.50, y: 0.0, yaw: 0.0, frame_id: sick_front_link, beams: 360, range_min: 0.1, range_max: 4.0, rate: 40.0, noise_sigma: 0.01}
        back: {x: -0.50, y: 0.0, yaw: 3.141592653589793, frame_id: sick_back_link, beams: 360, range_min: 0.1, range_max: 4.0, rate: 40.0, noise_sigma: 0.01}
      timing_topics: [/front/lines, /back/lines]
      end_states: [End, Lost]
    remap: {front_scan: /front/scan, back_scan: /back/scan, wheel_command: /wheels/command,
            truth: /sim/truth, nav_state: /nav/state}

  - name: filter_front
    type: engrais::LidarFilter
    parameters:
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

  - name: selector
    type: engrais::RowSelector
    parameters:
      period: 0.25
      lidars:
        front: {x: 0.50, y: 0.0, yaw: 0.0}
        back: {x: -0.50, y: 0.0, yaw: 3.141592653589793}
      use_points: true
      selector: {num_lines: 4, init_samples: 10, consistency_tolerance: 0.12,
                 consistency_angle: 0.15, refine_spacing: true, spacing_prior_weight: 200.0,
                 spacing_gate: 0.15, slip_tolerance: 0.25, jump_gate: 0.2, jump_angle: 0.2,
                 jump_relock_cycles: 3}
    remap: {front_lines: /front/lines, back_lines: /back/lines, front_points: /front/points,
            back_points: /back/points, selection: /nav/selection, lane_shift: /nav/lane_shift}

  - name: fuzzy
    type: engrais::FuzzyController
    parameters: {max_speed: 0.22}
    remap: {inputs: /nav/control_inputs, command: /nav/lane_command}

  - name: fsm
    type: engrais::RowFsm
    parameters:
      lidar_silence_timeout: 0.5
      ratio_gain: 1.5
      lane_filter: {enabled: true, offset_gain: 0.35, angle_gain: 0.35, offset_gate: 0.08,
                    angle_gate: 0.12, max_rejects: 4}
      clearance: {enabled: true, near: 0.0, far: 1.8, band: 0.2, wheel_outer: 0.35, margin: 0.10,
                  max_shift: 0.03, gain: 0.3}
      fsm: {lanes: 5, end_of_row_band: 0.12, end_of_row_points: 3}
    remap: {selection: /nav/selection, control_inputs: /nav/control_inputs,
            lane_command: /nav/lane_command, lane_shift: /nav/lane_shift,
            wheel_command: /wheels/command, state: /nav/state}
