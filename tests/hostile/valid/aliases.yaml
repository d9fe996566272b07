# odd but valid: an anchor and an alias
parameters: {mu: 0.1, alpha: 15, K: 0.9}
initial: {xi: &v 0.05, theta: *v}
