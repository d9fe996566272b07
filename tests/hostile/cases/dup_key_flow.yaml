# hostile: a key twice in flow
parameters: {mu: 0.1, alpha: 15, K: 0.9, K: 0.8}
