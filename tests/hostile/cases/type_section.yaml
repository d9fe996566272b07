# hostile: section not a mapping
parameters: [1, 2]
