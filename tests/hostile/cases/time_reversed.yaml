# hostile: tau_end before tau_start
parameters: {mu: 0.1, alpha: 15, K: 0.9}
time: {tau_start: 10, tau_end: 5}
