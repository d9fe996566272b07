# odd but valid: a Unicode name (sanitised to a safe folder name)
name: Größe
parameters: {mu: 0.1, alpha: 15, K: 0.9}
