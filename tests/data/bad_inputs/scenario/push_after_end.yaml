# Bad input: a push starting after the run.
# expect: pushes[0].t_start_s: expected a time before the end of the run (8 s)
# expect: got 9
robot:
  preset: hrp4_seed
walk:
  start: [0.0, 0.0, 0.0]
  goal: [2.0, 0.0, 0.0]
  steps: 9
plant: ideal
pushes:
  - t_start_s: 9.0
    duration_s: 0.10
    force_n: [94.0, 0.0]
timing:
  control_period_s: 0.01
  duration_s: 8.0
