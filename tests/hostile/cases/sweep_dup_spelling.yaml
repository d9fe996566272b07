# hostile: one value spelled twice
parameters: {mu: 0.1, alpha: 15, K: [0.9, 9e-1]}
