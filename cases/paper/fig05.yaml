# Paper Fig. 5 (and Figs 8b/d, 9b/d): time histories for three values of c2
# Values the paper gives: c2 = 0.01, 0.02, 0.03 (omega1 = 2.5, omega2 = 2.2 1/s and c1 = 0.02 assumed)
# Values the paper does not give, chosen here (same in every paper case):
#   M = 1 kg, m = 0.1 kg (so mu = m/2J = 0.0455, alpha = 3J/m = 33, mu*alpha = 3/2),
#   f = 0.002, p = 0.6 (forcing away from the small divisors p = 1, p = K, so the
#   non-resonant multiple-scales solution of Sec. 3 applies), g = 9.81 m/s^2 (so l = 3g/(2 omega2^2)),
#   initial state xi = 0.05, theta = 0.1 rad, at rest; tau in [0, 200].
name: fig05
title: "Fig. 5 — time histories of ξ and θ for c₂ = 0.01, 0.02, 0.03"
description: >
  The paper's Fig. 5: hinge damping c₂ varies; ω₁ = 2.5 s⁻¹, ω₂ = 2.2 s⁻¹ and c₁ = 0.02
  assumed. The same cases give Figs 8 and 9 (b, d). (The paper's unit m⁻² for c₂ is wrong:
  c₂ is dimensionless.)
paper_figures: {time_history: "Fig. 5", modulation: "Figs 8 and 9 (b, d)"}
model: full
parameters: {omega1: 2.5, omega2: 2.2, c1: 0.02, c2: [0.01, 0.02, 0.03], M: 1.0, m: 0.1, f: 0.002, p: 0.6}
initial: {xi: 0.05, xi_dot: 0, theta: 0.1, theta_dot: 0}
time: {tau_end: 200, dtau: 0.05}
solver: {method: adams, rtol: 1.0e-10, atol: 1.0e-12}
animation: {width: 640, height: 360, time_unit: seconds, start: 0, end: 24, fps: 10, x_scale: 3}
