# hostile: colour out of 0..1
parameters: {mu: 0.1, alpha: 15, K: 0.9}
animation: {cart_color: [0.2, 1.5, 0.1]}
