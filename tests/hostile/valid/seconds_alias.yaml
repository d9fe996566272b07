# odd but valid: time_unit s, physical form
parameters: {M: 1, m: 0.1, l: 0.3, k: 6.25}
animation: {time_unit: s, start: 0, end: 5, fps: 5}
