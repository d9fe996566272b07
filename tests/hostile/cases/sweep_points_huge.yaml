# hostile: sweep_points 1e6
parameters: {mu: 0.1, alpha: 15, K: 0.9}
analysis: {sweep_points: 1e6}
