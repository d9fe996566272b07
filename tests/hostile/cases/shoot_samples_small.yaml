# hostile: fewer samples per period than the harmonics need
parameters: {mu: 0.1, alpha: 15, K: 0.9}
analysis: {shoot_samples: 4}
