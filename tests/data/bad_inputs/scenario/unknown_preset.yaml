# Bad input: a preset that does not exist.
# expect: robot.preset: expected one of hrp4_seed|hrp4_tro2020
# expect: 'hrp5'
robot:
  preset: hrp5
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
