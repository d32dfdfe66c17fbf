# Bad input at simulate time: a trajectory sampled every 0.1 us (7e7 samples).
# args: --controller dcm
# expect: planner: expected a unicycle trajectory of at most 1e+06 samples
# expect: sample_time 1e-07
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
planner: {sample_time: 1e-7}
