# hostile: dtau giving 5e7 samples
parameters: {mu: 0.1, alpha: 15, K: 0.9}
time: {tau_end: 200, dtau: 4e-6}
