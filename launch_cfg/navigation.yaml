# The navigation, as validated in simulation: one file that launch_cfg/sim.yaml and
# launch_cfg/robot.yaml both include (docs/graph-files.md, "Includes"), so the robot drives with
# the parameters the simulation tested. Not a graph of its own: the including graph places it on
# a host, declares the lidars' and wheels' topics it reads, describes the robot (the lidars'
# mounts, the body: its robot section) and may override a parameter or a remap for its own
# hardware (the robot's FSM obeys a heartbeat and a drive mode).
#
#   /front/lines, /back/lines, /front/points, /back/points, /wheels/left|right/status
#     -> RowSelector -> /nav/selection -> RowFsm -> /nav/control_inputs -> FuzzyController
#     -> /nav/lane_command -> RowFsm -> /wheels/command, /nav/state
#   /front/scan, /back/scan, /nav/selection -> ObstacleDetector -> /nav/corridor -> RowFsm
#
# Its components are in the namespace nav: a port that is not remapped is /nav/PORT (the stages'
# topics above), and the remaps left are the navigation's topics outside it.
namespace: nav

topics:
  # Between the navigation stages: reliable, a lost lane shift would misplace every row slot.
  /nav/selection: {type: engrais_msgs/msg/RowSelection, depth: 10}
  /nav/mount_check: {type: engrais_msgs/msg/MountCheck, depth: 10}
  /nav/control_inputs: {type: engrais_msgs/msg/ControlInputs, depth: 10}
  /nav/lane_command: {type: engrais_msgs/msg/WheelCommand, depth: 10}
  /nav/state: {type: engrais_msgs/msg/NavState, depth: 10}
  /nav/corridor: {type: engrais_msgs/msg/CorridorCheck, reliability: best_effort, depth: 10}

components:
  # Anything in the corridor ahead (front lidar) or behind (back lidar) that is not a stem or a
  # row's plant (the rows' direction from the selection); the FSM stops for it (obstacle_stop
  # below). Both lidars' scans come to it (about 100 kB/s on the robot's network). The lidars'
  # mounts are the robot section's.
  - name: obstacles
    type: engrais::ObstacleDetector
    parameters:
      corridor: {half_width: 0.40, body_end: 0.55, range: 1.5, stem_width: 0.09}
      diagnostics_period: 1.0  # each lidar's scan rate and corridor
    remap: {front_scan: /front/scan, back_scan: /back/scan, diagnostics: /diagnostics}

  # One period every 250 ms: the selector closes the period and publishes the rows, the FSM asks
  # the fuzzy controller for the wheels while it follows a lane and commands them. The TiM's
  # 0.25 s windows carry about 4 scans x repeats per lidar. The selector fuses the lidars' lines
  # at the robot section's mounts (lidars: {front: {x, y, yaw}} here would replace them).
  - name: selector
    type: engrais::RowSelector
    parameters:
      period: 0.25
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
            back_points: /back/points, left_status: /wheels/left/status,
            right_status: /wheels/right/status}

  - name: fuzzy
    type: engrais::FuzzyController
    parameters: {max_speed: 0.22}
    remap: {inputs: control_inputs, command: lane_command}  # /nav/control_inputs, ...

  # The FSM commands the wheels directly (/wheels/command); a graph with a teleoperation mixer
  # remaps wheel_command to the mixer's input.
  - name: fsm
    type: engrais::RowFsm
    parameters:
      lidar_silence_timeout: 0.5
      ratio_gain: 1.5    # lane ratio gain before the fuzzy controller (saturated)
      clearance: {enabled: true, near: 0.0, far: 1.8, band: 0.2, wheel_outer: 0.35, margin: 0.10,
                  max_shift: 0.03, gain: 0.3, reach_inside: 0.02}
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
    remap: {resume: /teleop/mode, left_status: /wheels/left/status,
            right_status: /wheels/right/status, wheel_command: /wheels/command,
            front_lines: /front/lines, back_lines: /back/lines, diagnostics: /diagnostics}
