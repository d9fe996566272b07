# hostile: sweep value a list
parameters: {mu: 0.1, alpha: 15, K: [0.9, [1]]}
