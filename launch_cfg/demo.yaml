# Demo graph: a counter and a checker. One process:   engrais-host --graph launch_cfg/demo.yaml
# Split over Fast DDS:  engrais-host --graph launch_cfg/demo.yaml --host source &
#                       engrais-host --graph launch_cfg/demo.yaml --host sink
graph:
  name: demo
  seed: 1
  clock: virtual

hosts: [source, sink]

topics:
  /demo/count:
    type: engrais_msgs/msg/Count
    reliability: reliable
    # A late-joining checker still gets every message.
    durability: transient_local
    depth: 1000

components:
  - name: counter
    type: engrais::DemoCounter
    host: source
    parameters: {count: 200, period: 0.005}
    remap: {count: /demo/count}
  - name: checker
    type: engrais::DemoChecker
    host: sink
    parameters: {expected: 200, timeout: 20.0}
    remap: {count: /demo/count}
