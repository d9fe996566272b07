# hostile: enum given a mapping
model: {a: 1}
parameters: {mu: 0.1, alpha: 15, K: 0.9}
