# Bad input at simulate time: a step-relative push starting after the 8 s run (never applied).
# args: --controller dcm
# expect: pushes[0].offset_s: expected a push that starts before the end of the run at t = 8 s
robot:
  preset: hrp4_seed
walk:
  start: [0.0, 0.0, 0.0]
  goal: [2.0, 0.0, 0.0]
  steps: 9
plant: ideal
pushes:
  - step: 6
    offset_s: 10
    duration_s: 0.10
    force_n: [94.0, 0.0]
timing:
  control_period_s: 0.01
  duration_s: 8.0
