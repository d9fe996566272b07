# hostile: NaN
parameters: {mu: 0.1, alpha: 15, K: .nan}
