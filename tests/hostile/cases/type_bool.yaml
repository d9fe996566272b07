# hostile: wrong type: bool
parameters: {mu: 0.1, alpha: 15, K: 0.9}
analysis: {exact: maybe}
