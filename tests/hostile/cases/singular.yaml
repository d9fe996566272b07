# hostile: singular mass matrix
parameters: {mu: 0.5, alpha: 4, K: 0.9}
