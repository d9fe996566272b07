# hostile: output q//r/ and q/r: one folder
name: x
output: q//r/
parameters: {mu: 0.1, alpha: 15, K: 0.9}
