# Bad input: a leading-zero integer (YAML 1.1 and yaml-cpp read 010 as octal 8).
# expect: walk.steps: expected an integer in [0, 10000] (without leading zeros
# expect: got '010'
robot:
  preset: hrp4_seed
walk:
  start: [0.0, 0.0, 0.0]
  goal: [2.0, 0.0, 0.0]
  steps: 010
plant: ideal
pushes:
  - step: 6
    offset_s: 0.15
    duration_s: 0.10
    force_n: [94.0, 0.0]
timing:
  control_period_s: 0.01
  duration_s: 8.0
