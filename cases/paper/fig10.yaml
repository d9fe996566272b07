# Paper Figs 10 and 11: frequency response a(sigma1), b(sigma1) for three values of omega1
# Values the paper gives: c1 = 0.03, sigma2 = 0.003, omega1 = 2.5, 2.7, 2.8 1/s, sigma1 in [-0.1, 0.1] (omega2 = 2.1 1/s and c2 = 0.03 assumed)
# Values the paper does not give, chosen here (same in every paper case):
#   M = 1 kg, m = 0.1 kg (so mu = m/2J = 0.0455, alpha = 3J/m = 33, mu*alpha = 3/2),
#   f = 0.002, p = 1 (forcing at omega1), g = 9.81 m/s^2 (so l = 3g/(2 omega2^2)),
#   initial state xi = 0.05, theta = 0.1 rad, at rest; tau in [0, 200].
name: fig10
title: "Figs 10–11 — frequency response of a and b for ω₁ = 2.5, 2.7, 2.8 s⁻¹"
description: >
  The paper's Figs 10 and 11: steady-state amplitudes a and b against the detuning σ₁ at
  c₁ = 0.03, σ₂ = 0.003. ω₂ = 2.1 s⁻¹ and c₂ = 0.03 assumed. Shown for the paper's
  modulation equations (34), for the corrected slow flow, and for the exact periodic
  responses of the full equations.
paper_claim: >
  (Sec. 6, Figs 10–11, c1 = 0.03, σ2 = 0.003) the fixed points are stable for −0.1 ≤ σ1 ≤ −0.052 at
  ω1 = 2.5, −0.1 ≤ σ1 ≤ −0.068 at ω1 = 2.7 and −0.1 ≤ σ1 ≤ −0.079 at ω1 = 2.8, and unstable above
  (the printed instability interval for ω1 = 2.7, "−0.068 < σ1 ≤ −0.1", is itself empty).
paper_figures: {frequency_response: "Figs 10 and 11"}
model: full
parameters: {omega1: [2.5, 2.7, 2.8], omega2: 2.1, c1: 0.03, c2: 0.03, M: 1.0, m: 0.1, f: 0.002, p: 1.0}
analysis: {sigma1_min: -0.1, sigma1_max: 0.1, sigma1_points: 201, sigma2: 0.003, exact: true, sweeps: true, accuracy_slopes: true}
initial: {xi: 0.05, xi_dot: 0, theta: 0.1, theta_dot: 0}
time: {tau_end: 200, dtau: 0.05}
solver: {method: adams, rtol: 1.0e-10, atol: 1.0e-12}
animation: {width: 640, height: 360, time_unit: seconds, start: 0, end: 24, fps: 10, x_scale: 3}
