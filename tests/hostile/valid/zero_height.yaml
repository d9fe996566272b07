# odd but valid: height_mm 0 (from the aspect), bounds at their ends
parameters: {mu: 0.1, alpha: 15, K: 0.9}
figures: {height_mm: 0, dpi: 50, font_pt: 30, width_mm: 10}
animation: {width: 16, height: 16, msaa: 16, png_level: 9}
