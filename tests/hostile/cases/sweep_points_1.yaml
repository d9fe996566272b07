# hostile: sweep_points 1
parameters: {mu: 0.1, alpha: 15, K: 0.9}
analysis: {sweep_points: 1}
