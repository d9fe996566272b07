# hostile: sigma1_max below sigma1_min
parameters: {mu: 0.1, alpha: 15, K: 0.9}
analysis: {sigma1_min: 0.1, sigma1_max: -0.1}
