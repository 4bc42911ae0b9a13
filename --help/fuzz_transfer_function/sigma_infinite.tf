0 0 0 1 inf
