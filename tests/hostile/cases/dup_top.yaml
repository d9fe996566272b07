# hostile: a top-level key twice
name: a
parameters: {mu: 0.1, alpha: 15, K: 0.9}
name: b
