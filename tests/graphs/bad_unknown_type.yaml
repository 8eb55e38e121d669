graph: {name: bad}
components:
  - name: first
    type: engrais::DemoCounter
  - name: second
    type: engrais::Nope
