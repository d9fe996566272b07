# odd but valid: number spellings
parameters: {mu: +0.1, alpha: 1.5E1, K: 9e-1, c1: 0., f: .002}
