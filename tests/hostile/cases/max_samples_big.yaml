# hostile: max_samples past its cap
parameters: {mu: 0.1, alpha: 15, K: 0.9}
time: {max_samples: 1e9}
