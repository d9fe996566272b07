# hostile: wide_range reversed (the upper end below the lower)
parameters: {mu: 0.1, alpha: 15, K: 0.9}
analysis: {wide_range: [0.2, -0.3]}
