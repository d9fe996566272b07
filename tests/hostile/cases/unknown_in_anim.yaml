# hostile: unknown key in a section
parameters: {mu: 0.1, alpha: 15, K: 0.9}
animation: {widht: 100}
