# hostile: negative tolerance
parameters: {mu: 0.1, alpha: 15, K: 0.9}
solver: {atol: -1e-9}
