# hostile: still_at outside the range
parameters: {mu: 0.1, alpha: 15, K: 0.9}
animation: {still_at: 500}
