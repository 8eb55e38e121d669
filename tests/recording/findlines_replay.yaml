# Recorded scans replayed through the simulation's filters and findlines alone:
#   engrais-host --graph tests/recording/findlines_replay.yaml --replay sim.mcap --topics /front/scan,/back/scan
graph:
  name: engrais-sim
  seed: 1
  clock: virtual

topics:
  /front/scan: {type: sensor_msgs/msg/LaserScan, reliability: best_effort, depth: 5}
  /back/scan: {type: sensor_msgs/msg/LaserScan, reliability: best_effort, depth: 5}

components:
  - name: filter_front
    type: engrais::LidarFilter
    parameters: {annulus: {r_min: 0.15, r_max: 4.0}, combination: intersection}
    remap: {scan: /front/scan, points: /front/points}
  - name: filter_back
    type: engrais::LidarFilter
    parameters: {annulus: {r_min: 0.15, r_max: 4.0}, combination: intersection}
    remap: {scan: /back/scan, points: /back/points}
  - name: findlines_front
    type: engrais::Findlines
    parameters: {algorithm: rgop}
    remap: {points: /front/points, lines: /front/lines}
  - name: findlines_back
    type: engrais::Findlines
    parameters: {algorithm: rgop}
    remap: {points: /back/points, lines: /back/lines}
