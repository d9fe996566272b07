# hostile: p and Omega both
parameters: {omega1: 2.5, omega2: 2.1, M: 1, m: 0.1, p: 0.6, Omega: 1.5}
