# hostile: formats only commas
parameters: {mu: 0.1, alpha: 15, K: 0.9}
figures: {formats: ",,,"}
