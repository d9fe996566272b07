# hostile: YAML syntax: unclosed flow
parameters: {mu: 0.1, alpha: [15
