robot: &r {preset: hrp4_seed, t_min_s: 0.25}
walk: {start: &p [0, 0, 0], goal: [2, 0, 0], steps: 9}
timing: {control_period_s: 1e-2, duration_s: 8.}
verdict: {}
pushes: []
