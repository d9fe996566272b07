# hostile: a shooting tolerance too loose to mean anything
parameters: {mu: 0.1, alpha: 15, K: 0.9}
analysis: {shoot_rtol: 0.5}
