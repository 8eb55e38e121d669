# The simulation graph with the wheel clearance's window starting 0.5 m ahead, the default
# before fa7b650: how the runs marked "row direction alone" were made, with
# `engrais-bench --graph docs/results/acquisition/overlays/clearance-near-0.5.yaml ...`.
extends: ../../../../launch_cfg/sim.yaml
parameters:
  fsm: {clearance: {near: 0.5}}
