# odd but valid: comments everywhere
parameters:   # the form
  mu: 0.1     # m/2J
  # between keys
  alpha: 15
  K: 0.9 # last
# at the end
