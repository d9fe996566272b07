# hostile: missing key of a form
parameters: {mu: 0.1, alpha: 15}
