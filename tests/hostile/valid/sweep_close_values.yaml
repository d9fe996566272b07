# odd but valid: sweep values equal to 6 digits keep distinct names
parameters: {mu: 0.1, alpha: 15, K: [0.9, 0.9000001]}
