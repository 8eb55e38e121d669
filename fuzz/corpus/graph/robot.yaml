graph:
  name: engrais-robot
  seed: 1
  clock: steady
  discovery_server: 192.168.10.105:11811

hosts: [rasp1, rasp2, rasp3, rasp4, central, pc]

topics:
  /back/scan: {type: sensor_msgs/msg/LaserScan, reliability: best_effort, depth: 5}
  /front/scan: {type: sensor_msgs/msg/LaserScan, reliability: best_effort, depth: 5}
  /back/points: {type: engrais_msgs/msg/PointSet, reliability: best_effort, depth: 5}
  /front/points: {type: engrais_msgs/msg/PointSet, reliability: best_effort, depth: 5}
  /back/lines: {type: engrais_msgs/msg/LineSet, reliability: reliable, depth: 50}
  /front/lines: {type: engrais_msgs/msg/LineSet, reliability: reliable, depth: 50}
  /nav/wheel_command: {type: engrais_msgs/msg/WheelCommand, reliability: reliable, depth: 10}
  /nav/state: {type: engrais_msgs/msg/NavState, reliability: reliable, depth: 10}
  /nav/selection: {type: engrais_msgs/msg/RowSelection, reliability: reliable, depth: 10}
  /nav/control_inputs: {type: engrais_msgs/msg/ControlInputs, reliability: reliable, depth: 10}
  /nav/lane_command: {type: engrais_msgs/msg/WheelCommand, reliability: reliable, depth: 10}
  /nav/lane_shift: {type: engrais_msgs/msg/LaneShift, reliability: reliable, depth: 10}
  /teleop/command: {type: engrais_msgs/msg/TeleopCommand, reliability: reliable, depth: 10}
  /teleop/mode: {type: engrais_msgs/msg/DriveMode, reliability: reliable, durability: transient_local, depth: 1}
  /wheels/command: {type: engrais_msgs/msg/WheelCommand, reliability: reliable, depth: 10}
  /safety/heartbeat: {type: engrais_msgs/msg/Heartbeat, reliability: reliable, depth: 10}
  /wheels/right/status: {type: engrais_msgs/msg/WheelStatus, reliability: best_effort, depth: 5}
  /wheels/left/status: {type: engrais_msgs/msg/WheelStatus, reliability: best_effort, depth: 5}

components:
  - name: motor_right
    type: engrais::MotorBridge
    host: rasp1
    parameters:
      wheel: right
      forward_is_clockwise: false
      device: /dev/ttyUSB0
      baud: 115200
      max_speed: 0.7
      send_period: 0.02
      poll_period: 0.25
      heartbeat_timeout: 0.5
      command_timeout: 1.0
    remap: {command: /wheels/command, heartbeat: /safety/heartbeat, status: /wheels/right/status}

  - name: motor_left
    type: engrais::MotorBridge
    host: rasp2
    parameters:
      wheel: left
      forward_is_clockwise: true
      device: /dev/ttyUSB0
      baud: 115200
      max_speed: 0.7
      send_period: 0.02
      poll_period: 0.25
      heartbeat_timeout: 0.5
      command_timeout: 1.0
    remap: {command: /wheels/command, heartbeat: /safety/heartbeat, status: /wheels/left/status}

  - name: lidar_back
    type: engrais::SickTim
    host: rasp3
    parameters: {host: 192.168.10.111, port: 2112, frame_id: sick_back_link, range_min: 0.05,
                 range_max: 25.0}
    remap: {scan: /back/scan}
  - name: filter_back
    type: engrais::LidarFilter
    host: rasp3
    parameters:
      box: {x_min: 0.05, x_max: 4.0, y_min: -2.0, y_max: 2.0}
      annulus: {r_min: 0.15, r_max: 4.0}
      combination: intersection
    remap: {scan: /back/scan, points: /back/points}
  - name: findlines_back
    type: engrais::Findlines
    host: rasp3
    parameters:
      algorithm: rgop
      repeat: {enabled: true, budget_fraction: 0.7, scan_period: 0.0667}
    remap: {points: /back/points, lines: /back/lines}

  - name: lidar_front
    type: engrais::SickTim
    host: rasp4
    parameters: {host: 192.168.10.112, port: 2112, frame_id: sick_front_link, range_min: 0.05,
                 range_max: 25.0}
    remap: {scan: /front/scan}
  - name: filter_front
    type: engrais::LidarFilter
    host: rasp4
    parameters:
      box: {x_min: 0.05, x_max: 4.0, y_min: -2.0, y_max: 2.0}
      annulus: {r_min: 0.15, r_max: 4.0}
      combination: intersection
    remap: {scan: /front/scan, points: /front/points}
  - name: findlines_front
    type: engrais::Findlines
    host: rasp4
    parameters:
      algorithm: rgop
      repeat: {enabled: true, budget_fraction: 0.7, scan_period: 0.0667}
    remap: {points: /front/points, lines: /front/lines}

  - name: selector
    type: engrais::RowSelector
    host: central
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
    host: central
    parameters: {max_speed: 0.22}
    remap: {inputs: /nav/control_inputs, command: /nav/lane_command}
  - name: fsm
    type: engrais::RowFsm
    host: central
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
            wheel_command: /nav/wheel_command, state: /nav/state}

  - name: heartbeat
    type: engrais::Heartbeat
    host: central
    parameters: {sender: central, period: 0.02}
    remap: {heartbeat: /safety/heartbeat, teleop: /teleop/command}
  - name: mixer
    type: engrais::TeleopMixer
    host: central
    parameters: {track: 0.55, max_wheel_speed: 0.7, initial_mode: manual}
    remap: {teleop: /teleop/command, mode: /teleop/mode, auto_command: /nav/wheel_command,
            command: /wheels/command}

  - name: ps4
    type: engrais::Ps4Teleop
    host: pc
    parameters:
      device: /dev/input/js0
      sender: pc
      max_linear: 0.5
      max_angular: 1.0
      deadzone: 0.1
      initial_mode: manual
    remap: {command: /teleop/command, mode: /teleop/mode, heartbeat: /safety/heartbeat}
