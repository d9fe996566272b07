# hostile: UTF-8 surrogate
parameters: {mu: 0.1, alpha: 15, K: 0.9}
title: Î¼í €
