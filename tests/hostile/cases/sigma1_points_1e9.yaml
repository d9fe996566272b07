# hostile: sigma1_points 1e9
parameters: {mu: 0.1, alpha: 15, K: 0.9}
analysis: {sigma1_points: 1e9}
