# hostile: list for a boolean
parameters: {mu: 0.1, alpha: 15, K: 0.9}
analysis: {exact: [true, false]}
