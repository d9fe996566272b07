# hostile: hex float
parameters: {mu: 0.1, alpha: 15, K: 0.9}
initial: {xi: 0x1p3x}
