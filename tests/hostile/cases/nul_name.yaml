# hostile: NUL (\u0000) in a name
name: "a\u0000b"
parameters: {mu: 0.1, alpha: 15, K: 0.9}
