# The real robot (docs/design/navigation.md, section 6): one graph spread over six hosts.
# Start each board with
#   engrais-host --graph launch_cfg/robot.yaml --host <rasp1|rasp2|rasp3|rasp4|central|pc>
#
# Boards (docs/design/navigation.md, section 6): rasp1 192.168.10.101 (right wheel), rasp2 .102
# (left wheel), rasp3 .103 (back lidar .111), rasp4 .104 (front lidar .112), central = the Jetson
# TX2 .105 or the PC .110 (navigation, heartbeat, mode mixer), pc .110 (teleoperation).
#
# Topic plan
#   lidar -> /back|front/scan -> LidarFilter -> /back|front/points -> Findlines -> /back|front/lines
#   /back/lines, /front/lines -> RowSelector (central) -> /nav/selection -> RowFsm (central)
#   RowFsm -> /nav/control_inputs -> FuzzyController (central) -> /nav/lane_command -> RowFsm
#   RowFsm -> /nav/wheel_command, /nav/state
#   PS4 or keyboard (pc) -> /teleop/command (linear m/s, angular rad/s, deadman, emergency)
#                        -> /teleop/mode (DriveMode, 0 manual / 1 automatic)
#   TeleopMixer (central): manual -> teleop set point mixed for a 0.55 m track,
#                          automatic -> /nav/wheel_command passed through   => /wheels/command
#   /wheels/command -> MotorBridge right (rasp1) and left (rasp2) -> /wheels/right|left/status
#                                                  -> RowSelector (odometry), RowFsm (stops)
#   Heartbeat (central, 20 ms) and the teleop's own heartbeat (pc) -> /safety/heartbeat; each
#   MotorBridge stops its wheel after 500 ms of silence or on an emergency flag.
graph:
  name: engrais-robot
  seed: 1
  clock: steady
  # Fast DDS discovery server on the central board (start fast-discovery-server there first).
  discovery_server: 192.168.10.105:11811

hosts: [rasp1, rasp2, rasp3, rasp4, central, pc, monitor]

# The lidars' mounts and frame ids, the track, the wheels and the body, shared with sim.yaml.
robot: {include: robot_description.yaml}

topics:
  # Scans and points: a late scan is worthless, a fresh one replaces it.
  /back/scan: {type: sensor_msgs/msg/LaserScan, reliability: best_effort, depth: 5}
  /front/scan: {type: sensor_msgs/msg/LaserScan, reliability: best_effort, depth: 5}
  /back/points: {type: engrais_msgs/msg/PointSet, reliability: best_effort, depth: 5}
  /front/points: {type: engrais_msgs/msg/PointSet, reliability: best_effort, depth: 5}
  /back/lines: {type: engrais_msgs/msg/LineSet, reliability: reliable, depth: 50}
  /front/lines: {type: engrais_msgs/msg/LineSet, reliability: reliable, depth: 50}
  # Commands and safety: reliable.
  /nav/wheel_command: {type: engrais_msgs/msg/WheelCommand, reliability: reliable, depth: 10}
  # The navigation's topics are launch_cfg/navigation.yaml's; these two replace its declarations
  # there with observe: on DDS for ROS 2 tools on a laptop although only central reads them.
  /nav/state: {type: engrais_msgs/msg/NavState, reliability: reliable, depth: 10, observe: true}
  /nav/selection: {type: engrais_msgs/msg/RowSelection, reliability: reliable, depth: 10,
                   observe: true}
  /diagnostics: {type: diagnostic_msgs/msg/DiagnosticArray, reliability: reliable, depth: 20}
  /teleop/command: {type: engrais_msgs/msg/TeleopCommand, reliability: reliable, depth: 10}
  /teleop/mode: {type: engrais_msgs/msg/DriveMode, reliability: reliable, durability: transient_local, depth: 1}
  /wheels/command: {type: engrais_msgs/msg/WheelCommand, reliability: reliable, depth: 10}
  /safety/heartbeat: {type: engrais_msgs/msg/Heartbeat, reliability: reliable, depth: 10}
  /wheels/right/status: {type: engrais_msgs/msg/WheelStatus, reliability: best_effort, depth: 5}
  /wheels/left/status: {type: engrais_msgs/msg/WheelStatus, reliability: best_effort, depth: 5}

components:
  # --- rasp1: right wheel ----------------------------------------------------------------------
  - name: motor_right
    type: engrais::MotorBridge
    host: rasp1
    parameters:
      wheel: right
      # Clockwise is seen from behind the wheel (docs/design/navigation.md, section 6). If that
      # is the inner side, forward is counter-clockwise on the right and clockwise on the left.
      # CHECK ON THE ROBOT with the wheels lifted before the first run.
      forward_is_clockwise: false
      device: /dev/ttyUSB0
      baud: 115200          # CHECK: the Ez-Wheel's baud rate is not documented in this project
      max_speed: 0.7        # m/s rim speed
      send_period: 0.02     # zero-order hold; the wheel needs a command at least every 0.1 s
      poll_period: 0.25     # velocity, battery and wheel structure
      heartbeat_timeout: 0.5
      command_timeout: 1.0  # navigation publishes every 0.25 s
    remap: {command: /wheels/command, heartbeat: /safety/heartbeat, status: /wheels/right/status}

  # --- rasp2: left wheel -----------------------------------------------------------------------
  - name: motor_left
    type: engrais::MotorBridge
    host: rasp2
    parameters:
      wheel: left
      forward_is_clockwise: true   # CHECK ON THE ROBOT (see motor_right)
      device: /dev/ttyUSB0
      baud: 115200
      max_speed: 0.7
      send_period: 0.02
      poll_period: 0.25
      heartbeat_timeout: 0.5
      command_timeout: 1.0
    remap: {command: /wheels/command, heartbeat: /safety/heartbeat, status: /wheels/left/status}

  # --- rasp3: back lidar -----------------------------------------------------------------------
  # In the namespace back: scan -> /back/scan -> filter -> /back/points -> findlines -> /back/lines.
  - name: lidar_back
    type: engrais::SickTim
    host: rasp3
    namespace: back
    parameters: {host: 192.168.10.111, port: 2112, frame_id: sick_back_link, range_min: 0.05,
                 range_max: 25.0}
  - name: filter_back
    type: engrais::LidarFilter
    host: rasp3
    namespace: back
    parameters:
      # The 270 degree field of view sees the robot's own plank behind the sensor: keep only what
      # is ahead of the lidar and within the crop rows' reach. Tune on the robot.
      box: {x_min: 0.05, x_max: 4.0, y_min: -2.0, y_max: 2.0}
      annulus: {r_min: 0.15, r_max: 4.0}
      combination: intersection
  - name: findlines_back
    type: engrais::Findlines
    host: rasp3
    namespace: back
    parameters:
      algorithm: rgop
      diagnostics_period: 1.0  # findlines time against its budget, on /diagnostics
      # Loop on each scan until 70 % of the period has elapsed (docs/design/findlines.md, section
      # 8); TiM at 15 Hz.
      repeat: {enabled: true, budget_fraction: 0.7, scan_period: 0.0667}
    remap: {diagnostics: /diagnostics}  # every component's, outside the namespace

  # --- rasp4: front lidar ----------------------------------------------------------------------
  - name: lidar_front
    type: engrais::SickTim
    host: rasp4
    namespace: front
    parameters: {host: 192.168.10.112, port: 2112, frame_id: sick_front_link, range_min: 0.05,
                 range_max: 25.0}
  - name: filter_front
    type: engrais::LidarFilter
    host: rasp4
    namespace: front
    parameters:
      box: {x_min: 0.05, x_max: 4.0, y_min: -2.0, y_max: 2.0}
      annulus: {r_min: 0.15, r_max: 4.0}
      combination: intersection
  - name: findlines_front
    type: engrais::Findlines
    host: rasp4
    namespace: front
    parameters:
      algorithm: rgop
      diagnostics_period: 1.0  # findlines time against its budget, on /diagnostics
      repeat: {enabled: true, budget_fraction: 0.7, scan_period: 0.0667}
    remap: {diagnostics: /diagnostics}

  # --- central: navigation, heartbeat, mode mixer ------------------------------------------------
  # The navigation validated in simulation: launch_cfg/navigation.yaml, which sim.yaml includes
  # too. Only what the robot has and the simulation has not is changed here.
  - include: navigation.yaml
    host: central
    parameters:
      # The heartbeat and the e-stop stop navigation's output too; manual mode pauses it,
      # automatic mode restarts it (and leaves End or Lost). use_wheel_status (navigation.yaml)
      # ends the stop states on the motor bridges' measured speeds, not yet tried on the robot:
      # use_wheel_status: false here and no status remaps bring back the rows-only test.
      fsm: {use_heartbeat: true, heartbeat_timeout: 0.5, use_mode: true, initial_mode: manual}
    # The FSM's command goes through the teleoperation mixer, which obeys the drive mode.
    remap:
      fsm: {wheel_command: /nav/wheel_command, heartbeat: /safety/heartbeat, mode: /teleop/mode}

  - name: heartbeat
    type: engrais::Heartbeat
    host: central
    parameters: {sender: central, period: 0.02}
    remap: {heartbeat: /safety/heartbeat, teleop: /teleop/command}
  - name: mixer
    type: engrais::TeleopMixer
    host: central
    parameters: {max_wheel_speed: 0.7, initial_mode: manual}  # the robot section's track
    remap: {teleop: /teleop/command, mode: /teleop/mode, auto_command: /nav/wheel_command,
            command: /wheels/command}
  # The live view: Foxglove connects to ws://<central>:8765. It shows the topics that reach
  # central (lines, points, selection, state, wheel commands); the scans stay on rasp3/rasp4.
  # 0.0.0.0 listens on every interface of the robot's network, which must be a closed one.
  - name: foxglove
    type: engrais::FoxgloveBridge
    host: central
    parameters: {address: 0.0.0.0, port: 8765}

  # --- pc: teleoperation -------------------------------------------------------------------------
  # The PS4 controller. For the keyboard instead, swap in:
  #  - name: keyboard
  #    type: engrais::KeyboardTeleop
  #    host: pc
  #    parameters: {linear_speed: 0.3, angular_speed: 0.6, sender: pc}
  #    remap: {command: /teleop/command, mode: /teleop/mode, heartbeat: /safety/heartbeat}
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

  # --- monitor: the graph's health (engrais-host --graph launch_cfg/robot.yaml --status) ------
  # On any machine of the network; a host of its own so that every board sends /diagnostics.
  - name: status
    type: engrais::StatusMonitor
    host: monitor
    parameters: {period: 1.0, stale_after: 3.0}
    remap: {diagnostics: /diagnostics}
