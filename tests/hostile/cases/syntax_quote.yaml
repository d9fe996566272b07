# hostile: YAML syntax: unclosed quote
parameters: {mu: 0.1, alpha: 15, K: 0.9}
title: "abc
