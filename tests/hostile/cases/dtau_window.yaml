# hostile: dtau larger than the window
parameters: {mu: 0.1, alpha: 15, K: 0.9}
time: {tau_end: 1, dtau: 2}
