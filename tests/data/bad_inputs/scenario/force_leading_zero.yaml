# Bad input: a number with a leading zero in a list (ambiguous: octal in YAML 1.1).
# expect: pushes[0].force_n[0]
# expect: without leading zeros
# expect: got '094'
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
    force_n: [094, 0.0]
timing:
  control_period_s: 0.01
  duration_s: 8.0
