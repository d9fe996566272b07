# A 2 x 2 study small enough for the shard and Slurm tests (seconds): forcing
# amplitude x frequency near the lower coupled mode, slow flows only.
name: tiny_study
title: "Tiny study (tests)"
model: full
parameters: {mu: 0.1, alpha: 15, K: 0.9, c1: 0.05, c2: 0.04, f: [0.002, 0.005], p: [0.6, 0.7]}
initial: {xi: 0.01, theta: 0.01}
time: {tau_end: 50, dtau: 0.1}
analysis: {exact: false, sigma1_min: -0.45, sigma1_max: -0.2, sigma1_points: 21, sigma2: 0.1}
animation: {width: 160, height: 90, time_unit: tau, start: 0, end: 2, fps: 2}
figures: {formats: "png"}
