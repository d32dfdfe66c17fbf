# Bad input: walk is a list.
# expect: walk: expected a mapping
# expect: a list
robot:
  preset: hrp4_seed
walk: [1, 2]
plant: ideal
pushes:
  - step: 6
    offset_s: 0.15
    duration_s: 0.10
    force_n: [94.0, 0.0]
timing:
  control_period_s: 0.01
  duration_s: 8.0
