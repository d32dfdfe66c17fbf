# A short run for the determinism test (tests/robustness/determinism_test.cc):
# the seed walk (examples/scenarios/seed_push_sagittal.yaml) for its first
# 1.0 s, pushed 0.1 s by 60 N at 45 degrees during the first step.
description: determinism check, 1 s of the seed walk with a diagonal push
robot:
  preset: hrp4_seed
walk:
  start: [0.0, 0.0, 0.0]
  goal: [2.0, 0.0, 0.0]
  steps: 9
planner: {}
controller: {}
plant: physical
pushes:
  - t_start_s: 0.6
    duration_s: 0.10
    force_n: [42.43, 42.43]
timing:
  control_period_s: 0.01
  duration_s: 1.0
