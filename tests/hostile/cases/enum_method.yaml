# hostile: bad enum: method
parameters: {mu: 0.1, alpha: 15, K: 0.9}
solver: {method: rk4}
