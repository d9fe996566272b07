# hostile: invalid UTF-8 lead byte
parameters: {mu: 0.1, alpha: 15, K: 0.9}
title: cafÿ
