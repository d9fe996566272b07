# hostile: field of view 180
parameters: {mu: 0.1, alpha: 15, K: 0.9}
animation: {fov_deg: 180}
