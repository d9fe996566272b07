# hostile: a sweep value twice
parameters: {mu: 0.1, alpha: 15, K: [0.9, 0.9]}
