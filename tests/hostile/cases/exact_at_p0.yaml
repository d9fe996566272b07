# hostile: exact_at at sigma1 = -1 (p = 0: no forcing period)
parameters: {mu: 0.1, alpha: 15, K: 0.9}
analysis: {exact_at: [-0.3, -1]}
