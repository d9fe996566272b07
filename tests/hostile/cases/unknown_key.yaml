# hostile: unknown key
parameters:
  mu: 0.1
  alpha: 15
  K: 0.9
  c11: 0.1
