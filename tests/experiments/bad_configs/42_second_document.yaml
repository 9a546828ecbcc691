# expect: expected one YAML document
name: bad
reference:
  - {type: step, final: 0.05}
initial:
  tip: [0.4, 0.0]
duration: 0.1
---
name: other #<<
