{robot: {preset: hrp4_seed}, walk: {start: [0,0,0], goal: [1,0,0], steps: 3}, timing: {duration_s: 4}, pushes: [{step: 3, duration_s: 0.1, force_n: [10, 0]}]}
