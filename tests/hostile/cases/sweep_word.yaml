# hostile: sweep value a word
parameters: {mu: 0.1, alpha: 15, K: [0.9, x]}
