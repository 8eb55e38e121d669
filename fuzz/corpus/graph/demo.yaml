graph:
  name: demo
  seed: 1
  clock: virtual

hosts: [source, sink]

topics:
  /demo/count:
    type: engrais_msgs/msg/Count
    reliability: reliable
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
