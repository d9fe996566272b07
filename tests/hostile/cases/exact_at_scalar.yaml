# hostile: exact_at given a number, not a list
parameters: {mu: 0.1, alpha: 15, K: 0.9}
analysis: {exact_at: -0.1}
