# odd but valid: empty sections
parameters: {mu: 0.1, alpha: 15, K: 0.9}
initial: {}
time: {}
paper_figures: {}
