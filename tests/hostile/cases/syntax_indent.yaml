# hostile: YAML syntax: bad indentation
parameters:
  mu: 0.1
 alpha: 15
