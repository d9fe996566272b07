# A parameter study beyond the paper: forcing amplitude f x cart damping c1
# around the lower coupled mode of the hysteresis example (mu = 0.1,
# alpha = 15, K = 0.9, c2 = 0.04).  Each case computes the exact frequency
# response over sigma1 in [-0.45, -0.2]; the study page maps the peak
# amplitudes, how many stable periodic orbits coexist (2 where the response
# folds) and the width of that hysteresis interval over (f, c1), with the
# table of every case in fold_study/study.html.  Each case also continues its
# folds in (sigma1, f) (fold2p): the cusp where they merge, row by row of c1,
# is drawn over the maps as the curve bounding the hysteresis region.
# 12 cases, ~2 CPU-s each:
#   cartpend run cases/examples/fold_study.yaml -o out/fold_study
name: fold_study
title: "Where the response folds: forcing amplitude × cart damping"
description: >
  μ = 0.1, α = 15 (μα = 3/2), K = 0.9, c₂ = 0.04, the exact periodic response over
  σ₁ ∈ [−0.45, −0.2] for f ∈ {0.004, 0.007, 0.01, 0.013} and c₁ ∈ {0.03, 0.05, 0.07}.
  Larger forcing and smaller damping bend the lower resonance peak over into a fold.
model: full
parameters: {mu: 0.1, alpha: 15, K: 0.9, c2: 0.04, p: 0.7,
             f: [0.004, 0.007, 0.01, 0.013],
             c1: [0.03, 0.05, 0.07]}
initial: {xi: 0.01, theta: 0.01}
time: {tau_end: 200, dtau: 0.05}
analysis: {exact: true, sweeps: false, sigma1_min: -0.45, sigma1_max: -0.2, sigma1_points: 31, sigma2: 0.1,
           fold2p: f, fold2p_range: [0.001, 0.02]}
animation: {width: 640, height: 360, time_unit: tau, start: 0, end: 40, fps: 4}
