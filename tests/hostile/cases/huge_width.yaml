# hostile: picture width 100000
parameters: {mu: 0.1, alpha: 15, K: 0.9}
animation: {width: 100000, height: 100000}
