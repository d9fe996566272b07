# hostile: wrong type: mapping for number
parameters: {mu: 0.1, alpha: 15, K: {a: 1}}
