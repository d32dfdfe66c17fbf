# Bad input: T_min > T_max.
# expect: robot.t_min_s: expected a value <= robot.t_max_s (0.65)
# expect: got 0.7
robot:
  preset: hrp4_seed
  t_min_s: 0.7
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
