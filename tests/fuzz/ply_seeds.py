#!/usr/bin/env python3
"""Writes PLY seeds for fuzz_ply into the folder given: the cube of tests/data/ok_cube.*, its
elements in every order (vertex, face and an 'edge' element the reader skips), in every format
(ascii, binary little and big endian), each vertex with a normal, the face lists counted by
uchar (the binary reader's direct path) or uint (its general one): 36 files.

  python3 tests/fuzz/ply_seeds.py DIR     (scripts/fuzz.sh runs it)
"""

import itertools
import os
import struct
import sys

POINTS = [
    (0.5, -1.25, 2.5), (1.75, -1.25, 2.5), (1.75, 0.0, 2.5), (0.5, 0.0, 2.5),
    (0.5, -1.25, 3.75), (1.75, -1.25, 3.75), (1.75, 0.0, 3.75), (0.5, 0.0, 3.75),
]
QUADS = [(0, 3, 2, 1), (4, 5, 6, 7), (0, 1, 5, 4), (2, 3, 7, 6), (0, 4, 7, 3), (1, 2, 6, 5)]
CENTRE = (1.125, -0.625, 3.125)
NORMALS = [tuple(-1.0 if p[k] < CENTRE[k] else 1.0 for k in range(3)) for p in POINTS]
EDGES = [(0, 1), (1, 2)]


def ply(fmt, order, count_type):
    ascii_ = fmt == "ascii"
    end = ">" if fmt == "binary_big_endian" else "<"
    count_code = "B" if count_type == "uchar" else "I"
    head = ["ply", "format %s 1.0" % fmt, "comment fuzz seed: elements %s" % " ".join(order)]
    body = [] if ascii_ else bytearray()
    for e in order:
        if e == "vertex":
            head.append("element vertex %d" % len(POINTS))
            head += ["property float %s" % p for p in ("x", "y", "z", "nx", "ny", "nz")]
            for p, n in zip(POINTS, NORMALS):
                if ascii_:
                    body.append(" ".join("%g" % v for v in p + n))
                else:
                    body += struct.pack(end + "6f", *(p + n))
        elif e == "face":
            head.append("element face %d" % len(QUADS))
            head.append("property list %s int vertex_indices" % count_type)
            for q in QUADS:
                if ascii_:
                    body.append(" ".join(str(i) for i in (len(q),) + q))
                else:
                    body += struct.pack(end + count_code + "4i", len(q), *q)
        else:
            head.append("element edge %d" % len(EDGES))
            head += ["property int vertex1", "property int vertex2"]
            for a, b in EDGES:
                if ascii_:
                    body.append("%d %d" % (a, b))
                else:
                    body += struct.pack(end + "2i", a, b)
    head.append("end_header")
    text = ("\n".join(head) + "\n").encode("ascii")
    return text + (("\n".join(body) + "\n").encode("ascii") if ascii_ else bytes(body))


def main():
    out = sys.argv[1]
    os.makedirs(out, exist_ok=True)
    for order in itertools.permutations(("vertex", "face", "edge")):
        for fmt in ("ascii", "binary_little_endian", "binary_big_endian"):
            for count_type in ("uchar", "uint"):
                name = "order-%s-%s-%s.ply" % ("-".join(order), fmt, count_type)
                with open(os.path.join(out, name), "wb") as f:
                    f.write(ply(fmt, order, count_type))


if __name__ == "__main__":
    main()
