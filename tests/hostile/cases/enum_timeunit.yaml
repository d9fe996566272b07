# hostile: bad enum: time_unit
parameters: {mu: 0.1, alpha: 15, K: 0.9}
animation: {time_unit: minutes}
