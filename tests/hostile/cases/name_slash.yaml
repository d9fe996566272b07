# hostile: name ../x (sanitised to .._x)
name: ../x
parameters: {mu: 0.1, alpha: 15, K: 0.9}
