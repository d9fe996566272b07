# hostile: a swept case's name given to another case
name: s
parameters: {mu: 0.1, alpha: 15, K: [0.9, 0.8]}
