# hostile: zero fps
parameters: {mu: 0.1, alpha: 15, K: 0.9}
animation: {fps: 0}
