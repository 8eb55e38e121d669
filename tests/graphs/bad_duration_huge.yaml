graph: {name: bad, duration: 1e300}
components:
  - {name: counter, type: engrais::DemoCounter}
