# hostile: negative stiffness
parameters: {M: 1, m: 0.5, l: 0.3, k: -10}
