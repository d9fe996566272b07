# hostile: a tall figure past the area cap
parameters: {mu: 0.1, alpha: 15, K: 0.9}
figures: {width_mm: 600, height_mm: 1000, dpi: 1200}
