# odd but valid: an empty name falls back to the file's name
name: ''
parameters: {mu: 0.1, alpha: 15, K: 0.9}
