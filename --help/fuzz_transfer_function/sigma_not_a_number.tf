# x
0 0 0 1 zero
