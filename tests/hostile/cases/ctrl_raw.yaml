# hostile: a raw control character
parameters: {mu: 0.1, alpha: 15, K: 0.9}
title: abcd
