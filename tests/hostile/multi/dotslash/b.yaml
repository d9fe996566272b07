# hostile: output ./y and name y: one folder
name: y
parameters: {mu: 0.1, alpha: 15, K: 0.9}
