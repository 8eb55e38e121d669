graph: {name: bad}
components:
  - name: counter
    type: engrais::DemoCounter
    remap: {cuont: /demo/count}
