# Bad input: a push lasting 0 s.
# expect: pushes[0].duration_s: expected a number in (0, 100]
# expect: got 0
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
    duration_s: 0
    force_n: [94.0, 0.0]
timing:
  control_period_s: 0.01
  duration_s: 8.0
