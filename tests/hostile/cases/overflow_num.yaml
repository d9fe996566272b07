# hostile: number past double range
parameters: {mu: 0.1, alpha: 15, K: 0.9}
initial: {xi: 1e999}
