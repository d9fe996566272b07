# hostile: vector given as a number
parameters: {mu: 0.1, alpha: 15, K: 0.9}
figures: {windows: 100}
