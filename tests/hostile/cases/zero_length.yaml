# hostile: zero length
parameters: {M: 1, m: 0.5, l: 0, k: 10}
