# hostile: output .git
output: .git
parameters: {mu: 0.1, alpha: 15, K: 0.9}
