# hostile: NUL in a quoted output
output: "a\0b"
parameters: {mu: 0.1, alpha: 15, K: 0.9}
