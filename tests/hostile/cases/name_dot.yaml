# hostile: name .
name: .
parameters: {mu: 0.1, alpha: 15, K: 0.9}
