# Bad input at simulate time: a unicycle crawling at 1 um/s needs 2e8 trajectory samples.
# args: --controller dcm
# expect: planner: expected a unicycle trajectory of at most 1e+06 samples
# expect: cruise_speed 1e-06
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
planner: {cruise_speed: 1e-6}
