# hostile: png_filter 6
parameters: {mu: 0.1, alpha: 15, K: 0.9}
animation: {png_filter: 6}
