# hostile: NUL in a quoted title
parameters: {mu: 0.1, alpha: 15, K: 0.9}
title: "x\x00y"
