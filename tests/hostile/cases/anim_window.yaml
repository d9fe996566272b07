# hostile: animation window outside the simulated range
parameters: {mu: 0.1, alpha: 15, K: 0.9}
animation: {time_unit: tau, start: 50, end: 500, fps: 1}
