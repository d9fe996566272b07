# odd but valid: frames exactly at max_frames
parameters: {mu: 0.1, alpha: 15, K: 0.9}
animation: {time_unit: tau, start: 0, end: 99, fps: 1, max_frames: 100}
