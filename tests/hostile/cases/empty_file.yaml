# hostile: empty file
