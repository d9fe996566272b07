# hostile: max_frames past the hard limit
parameters: {mu: 0.1, alpha: 15, K: 0.9}
animation: {max_frames: 1e8}
