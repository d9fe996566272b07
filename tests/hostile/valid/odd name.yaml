# odd but valid: a file name with a space
parameters: {mu: 0.1, alpha: 15, K: 0.9}
