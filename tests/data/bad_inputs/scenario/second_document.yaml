# Bad input: a second YAML document (was silently ignored).
# expect: <document>: expected one YAML document, got 2
# expect: the second starts at line 19
robot:
  preset: hrp4_seed
walk:
  start: [0.0, 0.0, 0.0]
  goal: [2.0, 0.0, 0.0]
  steps: 9
plant: ideal
pushes:
  - step: 6
    offset_s: 0.15
    duration_s: 0.10
    force_n: [94.0, 0.0]
timing:
  control_period_s: 0.01
  duration_s: 8.0
---
robot: {preset: hrp4_seed, mass_kg: 80}
