graph: {name: namespaces}
namespace: robot
topics:
  /robot/front/count: {depth: 5}
components:
  - name: counter
    type: engrais::DemoCounter
    namespace: front
    parameters: {count: 1, period: 1}
  - name: checker
    type: engrais::DemoChecker
    namespace: /robot/front
    remap: {count: count}
  - name: other
    type: engrais::DemoChecker
    namespace: /
    remap: {count: /robot/front/count}
