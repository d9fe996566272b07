# hostile: vector of the wrong length
parameters: {mu: 0.1, alpha: 15, K: 0.9}
animation: {camera_eye: [1, 2]}
