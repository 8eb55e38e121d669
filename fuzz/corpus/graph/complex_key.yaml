?
    reliability: reliable
    durability: transient_local
    depth: 1000

components:
  - name: counter
    type: engrais::DemoCounter
    host: source
    parameters: {count: 200, period: 0.005}
    remap: {count:+ /demo/count}
  - name: checker
    type: engrais::Dem   relia