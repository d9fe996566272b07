# hostile: wrong type: list for string
parameters: {mu: 0.1, alpha: 15, K: 0.9}
title: [a, b]
