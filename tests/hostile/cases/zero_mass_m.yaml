# hostile: zero link mass
parameters: {M: 1, m: 0, l: 0.3, k: 10}
