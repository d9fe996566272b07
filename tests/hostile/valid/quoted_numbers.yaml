# odd but valid: numbers in quotes, tags
parameters: {mu: "0.1", alpha: '15', K: !!float 0.9}
