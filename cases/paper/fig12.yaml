# Paper Figs 12 and 13: frequency response a(sigma1), b(sigma1) for three values of c1
# Values the paper gives: omega1 = 2.5 1/s, sigma2 = 0.003, c1 = 0.03, 0.04, 0.05 (omega2 = 2.1 1/s and c2 = 0.03 assumed)
# Values the paper does not give, chosen here (same in every paper case):
#   M = 1 kg, m = 0.1 kg (so mu = m/2J = 0.0455, alpha = 3J/m = 33, mu*alpha = 3/2),
#   f = 0.002, p = 1 (forcing at omega1), g = 9.81 m/s^2 (so l = 3g/(2 omega2^2)),
#   initial state xi = 0.05, theta = 0.1 rad, at rest; tau in [0, 200].
name: fig12
title: "Figs 12–13 — frequency response of a and b for c₁ = 0.03, 0.04, 0.05"
description: >
  The paper's Figs 12 and 13: steady-state amplitudes against σ₁ at ω₁ = 2.5 s⁻¹,
  σ₂ = 0.003, for three cart dampings. ω₂ = 2.1 s⁻¹ and c₂ = 0.03 assumed.
paper_claim: >
  (Sec. 6, Figs 12–13, ω1 = 2.5, σ2 = 0.003) the fixed points are stable for −0.1 ≤ σ1 ≤ −0.051 at
  c1 = 0.03, −0.1 ≤ σ1 ≤ −0.08 at c1 = 0.04 and −0.1 ≤ σ1 ≤ −0.098 at c1 = 0.05, and unstable above.
paper_figures: {frequency_response: "Figs 12 and 13"}
model: full
parameters: {omega1: 2.5, omega2: 2.1, c1: [0.03, 0.04, 0.05], c2: 0.03, M: 1.0, m: 0.1, f: 0.002, p: 1.0}
analysis: {sigma1_min: -0.1, sigma1_max: 0.1, sigma1_points: 201, sigma2: 0.003, exact: true, sweeps: true, accuracy_slopes: true}
initial: {xi: 0.05, xi_dot: 0, theta: 0.1, theta_dot: 0}
time: {tau_end: 200, dtau: 0.05}
solver: {method: adams, rtol: 1.0e-10, atol: 1.0e-12}
animation: {width: 640, height: 360, time_unit: seconds, start: 0, end: 24, fps: 10, x_scale: 3}
