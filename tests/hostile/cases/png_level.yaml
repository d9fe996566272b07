# hostile: png_level 10
parameters: {mu: 0.1, alpha: 15, K: 0.9}
animation: {png_level: 10}
