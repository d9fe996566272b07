# hostile: unknown section
paramters: {mu: 0.1}
