%YAML 1.1
---
# odd but valid: directive and document markers
parameters: {mu: 0.1, alpha: 15, K: 0.9}
...
