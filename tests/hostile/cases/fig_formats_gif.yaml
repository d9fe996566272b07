# hostile: format gif
parameters: {mu: 0.1, alpha: 15, K: 0.9}
figures: {formats: "png,gif"}
