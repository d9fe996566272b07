# hostile: root a scalar
hello
