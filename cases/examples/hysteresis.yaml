# A dimensionless case (the reference trajectories' parameters, forcing doubled)
# whose exact frequency response folds: between sigma1 = -0.3625 and -0.2441
# three periodic orbits coexist, the up-sweep jumps at the upper fold, and
# Neimark-Sacker points at sigma1 = -0.3407 and -0.2218 bound an interval of
# amplitude-modulated (quasi-periodic) motion, where the time sweeps do not
# settle.  Not one of the paper's figures: cartpend run cases/examples/hysteresis.yaml
name: hysteresis
title: "Hysteresis and amplitude modulation in the exact frequency response"
description: >
  μ = 0.1, α = 15 (μα = 3/2), K = 0.9, c₁ = 0.05, c₂ = 0.04, f = 0.01 over σ₁ ∈ [−0.45, −0.2],
  around the lower coupled natural frequency. The exact periodic responses of the full
  equations fold twice and lose stability through Neimark–Sacker bifurcations; the up- and
  down-sweeps in time (sweep_up.csv, sweep_down.csv) show the jump and the unsettled band.
model: full
parameters: {mu: 0.1, alpha: 15, K: 0.9, c1: 0.05, c2: 0.04, f: 0.01, p: 0.7}
initial: {xi: 0.01, theta: 0.01}
time: {tau_end: 200, dtau: 0.05}
# hb: harmonic balance beside shooting; fold2p: the folds and NS points continued in f (the
# hysteresis region closes at a cusp near f = 0.0039, the modulated band above f = 0.0083)
analysis: {exact: true, sweeps: true, accuracy_slopes: true, sigma1_min: -0.45, sigma1_max: -0.2, sigma1_points: 51, sigma2: 0.1,
           hb: true, fold2p: f, fold2p_range: [0.002, 0.03]}
animation: {width: 640, height: 360, time_unit: tau, start: 0, end: 60, fps: 4}
