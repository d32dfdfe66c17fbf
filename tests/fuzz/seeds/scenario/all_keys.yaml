description: every key the loader knows, with non-default values
robot:
  preset: hrp4_tro2020
  mass_kg: 42.5
  com_height_m: 0.78
  gravity_mps2: 9.81
  t_min_s: 0.3
  t_max_s: 0.9
  ell_m: 0.18
  d_ax_m: 0.4
  d_ay_m: 0.06
  d_zx_m: 0.1
  d_zy_m: 0.07
  double_support_fraction: 0.1
walk:
  start: [0.5, -0.2, 0.1]
  goal: [3.0, 1.0, 0.7]
  steps: 0
planner: {step_length_m: 0.2}
controller:
  name: ismpc
  dcm: {gain: 2.0}
  ismpc: {horizon: 100}
plant: physical
pushes:
  - t_start_s: 2.5
    duration_s: 0.2
    force_n: [-30.0, 45.5]
  - step: 4
    offset_s: 0.05
    duration_s: 0.1
    force_n: [0, 78]
verdict:
  settle_time_s: 1.5
  max_com_speed_mps: 0.1
  capture_steps: 2
timing:
  control_period_s: 0.005
  duration_s: 6.0
