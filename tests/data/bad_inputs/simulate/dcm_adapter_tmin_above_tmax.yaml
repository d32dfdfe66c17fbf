# Bad input at simulate time (valid for the loader): step adapter T_min > T_max.
# args: --controller dcm
# expect: controller.dcm.step_adapter.t_min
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
controller:
  dcm:
    step_adapter: {t_min: 0.7, t_max: 0.6}
