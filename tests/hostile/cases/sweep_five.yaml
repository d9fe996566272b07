# hostile: five sweep keys
parameters: {mu: [0.1], alpha: [15], K: [0.9], c1: [0.1], c2: [0.1]}
