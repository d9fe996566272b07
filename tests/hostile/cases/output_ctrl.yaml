# hostile: output with a control character
output: "a\tb"
parameters: {mu: 0.1, alpha: 15, K: 0.9}
