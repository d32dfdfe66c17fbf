# Bad input: no walk section.
# expect: walk: expected a mapping with start, goal, steps
# expect: missing
robot:
  preset: hrp4_seed
plant: ideal
pushes:
  - step: 6
    offset_s: 0.15
    duration_s: 0.10
    force_n: [94.0, 0.0]
timing:
  control_period_s: 0.01
  duration_s: 8.0
