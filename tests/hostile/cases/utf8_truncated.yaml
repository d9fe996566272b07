# hostile: UTF-8 truncated at end of file
parameters: {mu: 0.1, alpha: 15, K: 0.9}
title: xâ‚