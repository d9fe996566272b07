# hostile: only comments
# nothing
