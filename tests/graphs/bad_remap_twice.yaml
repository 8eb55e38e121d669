graph: {name: bad}
components:
  - name: counter
    type: engrais::DemoCounter
    remap: {count: /a, count: /b}
