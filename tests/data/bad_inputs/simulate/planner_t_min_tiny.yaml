# Bad input at simulate time: a planner step of at least 1 ms.
# args: --controller dcm
# expect: planner.t_min: expected a number in [0.05, 10], got 0.001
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
planner: {t_min: 0.001, sample_time: 0.001}
