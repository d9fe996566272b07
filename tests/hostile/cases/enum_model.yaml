# hostile: bad enum: model
model: tiny
parameters: {mu: 0.1, alpha: 15, K: 0.9}
