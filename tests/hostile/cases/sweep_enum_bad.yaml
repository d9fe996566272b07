# hostile: enum sweep with a bad word
model: [full, tiny]
parameters: {mu: 0.1, alpha: 15, K: 0.9}
