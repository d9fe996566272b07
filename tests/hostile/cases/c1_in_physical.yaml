# hostile: dimensionless key in the physical form
parameters: {M: 1, m: 0.5, l: 0.3, k: 10, c1: 0.1}
