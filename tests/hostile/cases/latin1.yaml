# hostile: a Latin-1 file
title: Grüße
parameters: {mu: 0.1, alpha: 15, K: 0.9}
