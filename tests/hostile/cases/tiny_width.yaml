# hostile: picture width 8
parameters: {mu: 0.1, alpha: 15, K: 0.9}
animation: {width: 8}
