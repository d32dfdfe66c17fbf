# The seed's own limits (issue #16, docs/results.md "Seed-literal limits"): the
# same walk and push as ../seed_push_lateral.yaml, with the DCM step adapter's box
# around the nominal step (kinematic_region: nominal, the seed's Table 2 read
# literally) and neither controller limited by the swing foot's reach
# (swing_reach: false), as in the seed and the papers. The plant is unchanged:
# in `physical` mode a step the swing foot cannot reach still lands short.
# The seed report's walk (§4.2, Table 3; formulations.md §4): HRP-4 walking
# 9 steps from the origin along +x, pushed on the CoM during the 6th step. Format: docs/plant-and-scenarios.md.
description: seed walk, 78 N lateral push during the 6th step (seed §4.2)
robot:
  preset: hrp4_seed        # 39 kg, h = 0.75 m, T in [0.2, 0.65] s, feet 0.08 x 0.08 m
walk:
  start: [0.0, 0.0, 0.0]   # midpoint of the initial feet: x [m], y [m], yaw [rad]
  goal: [2.0, 0.0, 0.0]    # where the unicycle heads: x [m], y [m], yaw [rad]
  steps: 9                 # after the two initial feet (Table 3's footsteps 2..10)
planner: {}                # the seed's planner settings (formulations/footsteps defaults)
controller:
  dcm:
    step_adapter: {kinematic_region: nominal, swing_reach: false}
  ismpc: {swing_reach: false}
plant: ideal               # the seed's simulation: the commanded ZMP is applied as is
pushes:
  - step: 6                # during the 6th step (the swing that lands footstep 6)
    offset_s: 0.15         # starting 0.15 s after footstep 5 lands (single support)
    duration_s: 0.10
    force_n: [0.0, 78.0]   # along y (lateral) [N]
timing:
  control_period_s: 0.01
  duration_s: 8.0
