# hostile: root not a mapping
- a
- b
