# hostile: font_pt 1
parameters: {mu: 0.1, alpha: 15, K: 0.9}
figures: {font_pt: 1}
