# hostile: a lone continuation byte
parameters: {mu: 0.1, alpha: 15, K: 0.9}
# comment €
