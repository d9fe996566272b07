# Paper Fig. 3 (and Figs 6b/d, 7b/d): time histories for three values of omega2
# Values the paper gives: omega2 = 2.1, 2.2, 2.3 1/s; c1 = 0.02; c2 = 0.03 (omega1 not restated: 2.5 1/s assumed)
# Values the paper does not give, chosen here (same in every paper case):
#   M = 1 kg, m = 0.1 kg (so mu = m/2J = 0.0455, alpha = 3J/m = 33, mu*alpha = 3/2),
#   f = 0.002, p = 0.6 (forcing away from the small divisors p = 1, p = K, so the
#   non-resonant multiple-scales solution of Sec. 3 applies), g = 9.81 m/s^2 (so l = 3g/(2 omega2^2)),
#   initial state xi = 0.05, theta = 0.1 rad, at rest; tau in [0, 200].
name: fig03
title: "Fig. 3 — time histories of ξ and θ for ω₂ = 2.1, 2.2, 2.3 s⁻¹"
description: >
  The paper's Fig. 3: the pendulum frequency ω₂ varies (the link length l = 3g/2ω₂² with it),
  ω₁ = 2.5 s⁻¹ assumed (the paper does not restate it), c₁ = 0.02, c₂ = 0.03.
  The same cases give Figs 6 and 7 (b, d).
paper_figures: {time_history: "Fig. 3", modulation: "Figs 6 and 7 (b, d)"}
model: full
parameters: {omega1: 2.5, omega2: [2.1, 2.2, 2.3], c1: 0.02, c2: 0.03, M: 1.0, m: 0.1, f: 0.002, p: 0.6}
initial: {xi: 0.05, xi_dot: 0, theta: 0.1, theta_dot: 0}
time: {tau_end: 200, dtau: 0.05}
solver: {method: adams, rtol: 1.0e-10, atol: 1.0e-12}
animation: {width: 640, height: 360, time_unit: seconds, start: 0, end: 24, fps: 10, x_scale: 3}
