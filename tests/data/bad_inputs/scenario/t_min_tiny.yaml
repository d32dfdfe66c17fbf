# Bad input: a shortest step of 1 ms.
# expect: robot.t_min_s: expected a number in [0.05, 10], got 0.001
robot:
  preset: hrp4_seed
  t_min_s: 0.001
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
