# t r g b sigma, with CRLF line ends and comments
0 0 0 1 0

0.5 0 1 0 2 # middle
1 1 0 0 4
