# hostile: missing value in flow
parameters: {mu: 0.1, alpha: 15, K: }
