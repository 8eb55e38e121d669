graph: {name: bad}
components:
  - name: counter
    type: engrais::DemoCounter
    parameters: {period: .inf}
