# Bad input at simulate time (valid for the loader): a push on a footstep the walk-to-goal plan does not have.
# args: --controller dcm
# expect: pushes[0].step: expected a footstep of the nominal plan
robot:
  preset: hrp4_seed
walk:
  start: [0.0, 0.0, 0.0]
  goal: [2.0, 0.0, 0.0]
  steps: 0
plant: ideal
pushes:
  - step: 60
    offset_s: 0.15
    duration_s: 0.10
    force_n: [94.0, 0.0]
timing:
  control_period_s: 0.01
  duration_s: 8.0
