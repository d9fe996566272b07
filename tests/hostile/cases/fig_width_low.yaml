# hostile: width_mm 5
parameters: {mu: 0.1, alpha: 15, K: 0.9}
figures: {width_mm: 5}
