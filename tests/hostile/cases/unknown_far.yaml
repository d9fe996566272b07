# hostile: unknown key, no suggestion
parameters: {mu: 0.1, alpha: 15, K: 0.9}
zzzzzzzz: 1
