# hostile: invalid UTF-8 continuation
parameters: {mu: 0.1, alpha: 15, K: 0.9}
description: caf√(
