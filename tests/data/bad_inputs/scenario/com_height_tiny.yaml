# Bad input: a CoM height of 1 mm (eta = 99 1/s: no humanoid LIP).
# expect: robot.com_height_m: expected a number in [0.1, 3], got 0.001
robot:
  preset: hrp4_seed
  com_height_m: 0.001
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
