# hostile: two files, one page name
name: z
parameters: {mu: 0.1, alpha: 15, K: 0.9}
