# hostile: msaa 17
parameters: {mu: 0.1, alpha: 15, K: 0.9}
animation: {msaa: 17}
