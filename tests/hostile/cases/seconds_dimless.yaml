# hostile: seconds without physical parameters
parameters: {mu: 0.1, alpha: 15, K: 0.9}
animation: {time_unit: seconds}
