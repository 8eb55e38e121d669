graph: {name: bad}
components:
  - name: counter
    type: engrais::DemoCounter
    namespace: front/2nd
