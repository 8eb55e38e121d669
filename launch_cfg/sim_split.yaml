# The simulation (launch_cfg/sim.yaml) split over the robot's boards as launch_cfg/robot.yaml
# places them: the simulated field on a host of its own in place of both lidars and both wheels,
# the front lidar's filter and findlines on rasp4, the back one's on rasp3, navigation on central.
# An overlay: every component, parameter and topic is sim.yaml's, so the two cannot drift apart.
#   build/release/bin/engrais-host --graph launch_cfg/sim_split.yaml             (one process)
#   fast-discovery-server -i 0 -l <central> -p 11811                              (on central)
#   engrais-host --graph launch_cfg/sim_split.yaml --host central --discovery-server <central>:11811
#   ... and the same with --host rasp4, rasp3 and field (the field last: it starts the clock of
#   the run and ends it when navigation reaches End or Lost).
extends: sim.yaml

graph:
  name: engrais-sim-split

hosts: [field, rasp4, rasp3, central]

place:
  field: field
  referee: field
  filter_front: rasp4
  findlines_front: rasp4
  filter_back: rasp3
  findlines_back: rasp3
  selector: central
  fuzzy: central
  fsm: central
  obstacles: central
