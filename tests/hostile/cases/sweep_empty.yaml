# hostile: empty sweep list
parameters: {mu: 0.1, alpha: 15, K: []}
