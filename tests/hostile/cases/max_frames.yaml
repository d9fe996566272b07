# hostile: frames past max_frames
parameters: {mu: 0.1, alpha: 15, K: 0.9}
animation: {time_unit: tau, start: 0, end: 60, fps: 1000, max_frames: 100}
