start: smooth
start: initial
