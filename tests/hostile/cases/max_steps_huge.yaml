# hostile: max_steps 1e12
parameters: {mu: 0.1, alpha: 15, K: 0.9}
solver: {max_steps: 1e12}
