# Paper Fig. 1: the model, rendered (a still from the animation)
# Values the paper gives: none (a schematic)
# Values the paper does not give, chosen here (same in every paper case):
#   M = 1 kg, m = 0.1 kg (so mu = m/2J = 0.0455, alpha = 3J/m = 33, mu*alpha = 3/2),
#   f = 0.002, p = 1 (forcing at omega1), g = 9.81 m/s^2 (so l = 3g/(2 omega2^2)),
#   initial state xi = 0.05, theta = 0.1 rad, at rest; tau in [0, 200].
name: fig01
title: "Fig. 1 — the cart-pendulum model"
description: >
  The paper's Fig. 1 (a schematic of the model) as a rendered still: cart on spring and
  dashpot, uniform link hinged to it, horizontal force F(t) at the link's lower end.
  Parameters as Fig. 2 with ω₁ = 2.5 s⁻¹; a larger initial swing makes the motion visible.
paper_figures: {model: "Fig. 1"}
model: full
parameters: {omega1: 2.5, omega2: 2.1, c1: 0.02, c2: 0.03, M: 1.0, m: 0.1, f: 0.002, p: 1.0}
initial: {xi: 0.05, xi_dot: 0, theta: 0.35, theta_dot: 0}
time: {tau_end: 200, dtau: 0.05}
solver: {method: adams, rtol: 1.0e-10, atol: 1.0e-12}
animation: {width: 1280, height: 720, time_unit: seconds, start: 0, end: 12, fps: 25, x_scale: 3, still_at: 1.5}
