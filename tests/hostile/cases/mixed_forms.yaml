# hostile: mixed parameter forms
parameters: {mu: 0.1, alpha: 15, K: 0.9, omega1: 2.5}
