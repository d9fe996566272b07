# hostile: missing parameters section
title: x
