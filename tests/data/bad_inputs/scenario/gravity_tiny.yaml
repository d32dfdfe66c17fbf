# Bad input: gravity 1e-6 m/s² (no LIP robot; the capture distance becomes kilometres).
# expect: robot.gravity_mps2: expected a number in [1, 30], got 1e-06
robot:
  preset: hrp4_seed
  gravity_mps2: 1e-6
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
