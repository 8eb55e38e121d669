graph: {name: bad, duration: .inf}
components:
  - {name: counter, type: engrais::DemoCounter}
