# odd but valid: model and method swept like numbers
model: [full, small-angle]
solver: {method: [adams, bdf]}
parameters: {mu: 0.1, alpha: 15, K: 0.9}
