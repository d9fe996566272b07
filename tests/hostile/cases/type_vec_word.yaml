# hostile: vector element not a number
parameters: {mu: 0.1, alpha: 15, K: 0.9}
animation: {background: [1, red, 0]}
