# The simulation graph with the lane estimate's correct_max_angle at 0.7 rad: how the runs
# marked "0.7 by overlay" were made before 0.7 became the default (9a000fd), with
# `engrais-bench --graph docs/results/acquisition/overlays/correct-max-angle-0.7.yaml ...`.
extends: ../../../../launch_cfg/sim.yaml
parameters:
  selector: {estimator: {correct_max_angle: 0.7}}
