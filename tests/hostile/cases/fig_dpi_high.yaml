# hostile: dpi 5000
parameters: {mu: 0.1, alpha: 15, K: 0.9}
figures: {dpi: 5000}
