# hostile: a key that is a list
[a, b]: 1
parameters: {mu: 0.1, alpha: 15, K: 0.9}
