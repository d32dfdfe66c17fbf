# Bad input at simulate time (valid for the loader): the multibody plant's mujoco: section.
# args: --controller ismpc --plant mujoco
# expect: mujoco.wbc.bogus
# expect: got an unknown key
robot:
  preset: hrp4_seed
walk:
  start: [0.0, 0.0, 0.0]
  goal: [2.0, 0.0, 0.0]
  steps: 9
plant: mujoco
pushes:
  - step: 6
    offset_s: 0.15
    duration_s: 0.10
    force_n: [94.0, 0.0]
timing:
  control_period_s: 0.01
  duration_s: 8.0
mujoco:
  wbc: {bogus: 1}
