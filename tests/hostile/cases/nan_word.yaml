# hostile: nan spelled by strtod
parameters: {mu: 0.1, alpha: 15, K: nan}
