# hostile: missing value
parameters:
  mu:
  alpha: 15
  K: 0.9
