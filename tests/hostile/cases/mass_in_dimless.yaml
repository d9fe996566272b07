# hostile: masses in the dimensionless form
parameters: {mu: 0.1, alpha: 15, K: 0.9, M: 1}
