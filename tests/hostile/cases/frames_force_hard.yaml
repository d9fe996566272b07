# hostile: force past the frame hard limit
parameters: {mu: 0.1, alpha: 15, K: 0.9}
animation: {time_unit: tau, start: 0, end: 200, fps: 1e6, force: true}
