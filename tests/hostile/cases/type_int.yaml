# hostile: wrong type: fraction for integer
parameters: {mu: 0.1, alpha: 15, K: 0.9}
solver: {max_steps: 2.5}
