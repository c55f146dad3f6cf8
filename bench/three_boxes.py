"""Writes a TetGen .poly of the seed's §3.4.2 case: a box holding two smaller boxes, three
regions, with region-wise volume constraints so the inner boxes are meshed finer.
usage: three_boxes.py OUT.poly OUTER_MAX_VOLUME INNER_MAX_VOLUME"""
import sys

out, outer_vol, inner_vol = sys.argv[1], float(sys.argv[2]), float(sys.argv[3])
boxes = [((0, 0, 0), (10, 10, 10)), ((2, 2, 2), (4.5, 4.5, 4.5)), ((5.5, 5.5, 3), (8, 8, 6))]
nodes, facets = [], []
for lo, hi in boxes:
    base = len(nodes)
    for k in range(8):
        nodes.append(tuple(hi[i] if (k >> i) & 1 else lo[i] for i in range(3)))
    quads = [(0, 2, 3, 1), (4, 5, 7, 6), (0, 1, 5, 4), (2, 6, 7, 3), (0, 4, 6, 2), (1, 3, 7, 5)]
    facets += [tuple(base + q for q in quad) for quad in quads]
with open(out, "w") as f:
    f.write("%d 3 0 0\n" % len(nodes))
    for i, p in enumerate(nodes):
        f.write("%d %g %g %g\n" % (i + 1, *p))
    f.write("%d 1\n" % len(facets))
    for i, q in enumerate(facets):
        f.write("1 0 %d\n4 %d %d %d %d\n" % (1 if i < 6 else 2 + (i - 6) // 6, *(v + 1 for v in q)))
    f.write("0\n3\n")
    f.write("1 1 1 1 1 %g\n" % outer_vol)
    f.write("2 3 3 3 2 %g\n" % inner_vol)
    f.write("3 7 7 4 3 %g\n" % inner_vol)
