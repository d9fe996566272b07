# odd but valid: yes/no/on/off booleans
parameters: {mu: 0.1, alpha: 15, K: 0.9}
analysis: {exact: no, sweeps: off, enabled: yes}
animation: {overlay: on}
