# odd but valid: CRLF line endings
name: crlf
parameters: {mu: 0.1, alpha: 15, K: 0.9}
time: {tau_end: 50}
