# hostile: overlong UTF-8 /
parameters: {mu: 0.1, alpha: 15, K: 0.9}
output: a¿Øb
