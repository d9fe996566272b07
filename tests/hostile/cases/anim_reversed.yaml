# hostile: animation end before start
parameters: {mu: 0.1, alpha: 15, K: 0.9}
animation: {time_unit: tau, start: 10, end: 5}
