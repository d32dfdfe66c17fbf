# Bad input: a push force of magnitude 1.13e5 N (each component in range; the flag's cap is on the magnitude).
# expect: pushes[0].force_n: expected a force of magnitude at most 100000 N
# expect: got 113137.084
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
    force_n: [80000, 80000]
timing:
  control_period_s: 0.01
  duration_s: 8.0
