# odd but valid: a UTF-8 byte-order mark
parameters: {mu: 0.1, alpha: 15, K: 0.9}
