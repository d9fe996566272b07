# hostile: tau_end 1e9
parameters: {mu: 0.1, alpha: 15, K: 0.9}
time: {tau_end: 1e9, dtau: 1e4}
