# hostile: an 8192 x 8192 picture
parameters: {mu: 0.1, alpha: 15, K: 0.9}
animation: {width: 8192, height: 8192}
