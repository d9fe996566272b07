# hostile: a key twice
parameters:
  mu: 0.1
  alpha: 15
  K: 0.9
  mu: 0.2
