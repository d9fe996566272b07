# odd but valid: a block-style sweep list
parameters:
  mu: 0.1
  alpha: 15
  K:
    - 0.9
    - 0.95
    - 1.0
