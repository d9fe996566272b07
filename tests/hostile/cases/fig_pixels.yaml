# hostile: a figure PNG past the pixel cap
parameters: {mu: 0.1, alpha: 15, K: 0.9}
figures: {width_mm: 1000, dpi: 2400}
