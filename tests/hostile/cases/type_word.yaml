# hostile: wrong type: word for number
parameters: {mu: 0.1, alpha: 15, K: fast}
