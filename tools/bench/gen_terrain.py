#!/usr/bin/env python3
"""gen_terrain.py N OUT.nff -- a rolling height field of 2*N*N triangles as
NFF `p 3` polygons (about 90 bytes each: N=708 gives 1M triangles, ~90 MB),
lit by one light, for the large-mesh rows of the benchmarks.  Generated,
never committed."""
import math
import sys

n, out = int(sys.argv[1]), sys.argv[2]
def h(i, j):
    x, y = i / n, j / n
    return 0.08 * math.sin(9 * x) * math.cos(7 * y) + 0.03 * math.sin(31 * x + 17 * y)
with open(out, "w") as f:
    f.write("b 0.3 0.4 0.6\nv\nfrom 0.5 -0.9 0.9\nat 0.5 0.45 0\nup 0 0 1\nangle 40\nhither 0.001\nresolution 512 512\n")
    f.write("l 2 -2 4\nf 0.7 0.6 0.45 0.8 0.2 20 0 0\n")
    pts = [[(i / n, j / n, h(i, j)) for j in range(n + 1)] for i in range(n + 1)]
    fmt = "%.6f %.6f %.6f\n"
    for i in range(n):
        for j in range(n):
            a, b, c, d = pts[i][j], pts[i + 1][j], pts[i + 1][j + 1], pts[i][j + 1]
            f.write("p 3\n" + fmt % a + fmt % b + fmt % c)
            f.write("p 3\n" + fmt % a + fmt % c + fmt % d)
