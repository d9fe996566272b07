# hostile: YAML syntax: tab indentation
parameters:
	mu: 0.1
