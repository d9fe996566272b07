# hostile: one case's folder inside another's
name: y
parameters: {mu: 0.1, alpha: 15, K: 0.9}
