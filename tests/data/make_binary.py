#!/usr/bin/env python3
"""Writes the binary (and CRLF) test files of meshlit's read_test next to this script.

Run it again after changing it: `python3 tests/data/make_binary.py`. Standard library only;
the output is the same on every machine (explicit byte orders, no timestamps).

  ok_cube_binary_le.ply   the cube of ok_cube.obj, binary little-endian, float x y z
  ok_cube_binary_be.ply   the same, binary big-endian, double x y z
  ok_cube_binary_be_float.ply  the same, binary big-endian, float32 x y z, uint8/int32 lists
  ok_cube_binary.stl      the 12 triangles of ok_cube_ascii.stl, binary
  obj_crlf.obj            obj_features.obj with CRLF line endings
  bad_truncated_binary.ply  binary PLY whose body ends inside vertex 5
  bad_face_index_binary.ply binary PLY whose face 1 names vertex 7 of 3
  bad_count.stl           binary STL declaring 13 triangles but holding 12
  bad_version.om          an OM header ('OM', 'P') with a version no OpenMesh supports
  ok_face_before_vertex_normals_binary.ply  the cube, binary little-endian, its face element
                          before its vertex element, x y z nx ny nz per vertex
"""

import os
import struct

HERE = os.path.dirname(os.path.abspath(__file__))

# The cube of ok_cube.obj: side 1.25, every coordinate exact in float, quads wound outward.
CUBE_POINTS = [
    (0.5, -1.25, 2.5), (1.75, -1.25, 2.5), (1.75, 0.0, 2.5), (0.5, 0.0, 2.5),
    (0.5, -1.25, 3.75), (1.75, -1.25, 3.75), (1.75, 0.0, 3.75), (0.5, 0.0, 3.75),
]
CUBE_QUADS = [(0, 3, 2, 1), (4, 5, 6, 7), (0, 1, 5, 4), (2, 3, 7, 6), (0, 4, 7, 3), (1, 2, 6, 5)]
CUBE_NORMALS = [(0, 0, -1), (0, 0, 1), (0, -1, 0), (0, 1, 0), (-1, 0, 0), (1, 0, 0)]


def cube_triangles():
    """Each quad as the fan (a b c) (a c d), with its facet normal, as ok_cube_ascii.stl."""
    for q, n in zip(CUBE_QUADS, CUBE_NORMALS):
        for tri in ((q[0], q[1], q[2]), (q[0], q[2], q[3])):
            yield n, tri


def write(name, data):
    with open(os.path.join(HERE, name), "wb") as f:
        f.write(data)


def ply_header(fmt, vertex_count, face_count, coord_type):
    return (
        "ply\n"
        "format %s 1.0\n"
        "comment meshlit test, written by make_binary.py\n"
        "element vertex %d\n"
        "property %s x\nproperty %s y\nproperty %s z\n"
        "element face %d\n"
        "property list uchar int vertex_indices\n"
        "end_header\n" % (fmt, vertex_count, coord_type, coord_type, coord_type, face_count)
    ).encode("ascii")


def ply_body(order, coord, points, faces):
    out = bytearray()
    for p in points:
        out += struct.pack(order + coord * 3, *p)
    for f in faces:
        out += struct.pack(order + "B", len(f))
        out += struct.pack(order + "i" * len(f), *f)
    return bytes(out)


def stl_binary(header_text, triangles, declared=None):
    header = header_text.encode("ascii")
    assert not header.startswith(b"solid") and len(header) <= 80
    tris = list(triangles)
    out = bytearray(header.ljust(80, b"\0"))
    out += struct.pack("<I", len(tris) if declared is None else declared)
    for n, tri in tris:
        out += struct.pack("<3f", *n)
        for i in tri:
            out += struct.pack("<3f", *CUBE_POINTS[i])
        out += struct.pack("<H", 0)
    return bytes(out)


def check_ascii_stl_is_not_binary(name):
    """A text STL whose bytes 80..83, read as a triangle count, matched its size would be
    taken for binary (by meshlit and by OpenMesh)."""
    data = open(os.path.join(HERE, name), "rb").read()
    if len(data) >= 84:
        (count,) = struct.unpack("<I", data[80:84])
        assert 84 + 50 * count != len(data), name + " would be read as binary STL"


def main():
    # Ordinary files, also read by OpenMesh in the comparison test.
    write("ok_cube_binary_le.ply",
          ply_header("binary_little_endian", 8, 6, "float") +
          ply_body("<", "f", CUBE_POINTS, CUBE_QUADS))
    write("ok_cube_binary_be.ply",
          ply_header("binary_big_endian", 8, 6, "double") +
          ply_body(">", "d", CUBE_POINTS, CUBE_QUADS))
    write("ok_cube_binary_be_float.ply",
          ply_header("binary_big_endian", 8, 6, "float32") +
          ply_body(">", "f", CUBE_POINTS, CUBE_QUADS))
    write("ok_cube_binary.stl", stl_binary("binary STL: meshlit test cube", cube_triangles()))

    # obj_features.obj with CRLF line endings (kept byte for byte by .gitattributes).
    text = open(os.path.join(HERE, "obj_features.obj"), "rb").read()
    assert b"\r" not in text
    write("obj_crlf.obj", text.replace(b"\n", b"\r\n"))

    # Elements in any order: the faces first (their indices name vertices not read yet), each
    # vertex with a normal, as in ok_face_before_vertex_normals_ascii.ply.
    centre = (1.125, -0.625, 3.125)
    corner_normals = [tuple(-1.0 if p[k] < centre[k] else 1.0 for k in range(3))
                      for p in CUBE_POINTS]
    header = (
        "ply\n"
        "format binary_little_endian 1.0\n"
        "comment meshlit test, written by make_binary.py: faces before vertices\n"
        "element face 6\n"
        "property list uchar int vertex_indices\n"
        "element vertex 8\n"
        "property float x\nproperty float y\nproperty float z\n"
        "property float nx\nproperty float ny\nproperty float nz\n"
        "end_header\n").encode("ascii")
    body = bytearray()
    for f in CUBE_QUADS:
        body += struct.pack("<B", len(f)) + struct.pack("<%di" % len(f), *f)
    for p, n in zip(CUBE_POINTS, corner_normals):
        body += struct.pack("<6f", *(p + n))
    write("ok_face_before_vertex_normals_binary.ply", header + bytes(body))

    # Bad files.
    full = ply_header("binary_little_endian", 8, 6, "float") + \
        ply_body("<", "f", CUBE_POINTS, CUBE_QUADS)
    body_start = full.index(b"end_header\n") + len(b"end_header\n")
    # 5 whole vertices (12 bytes each) and the x of vertex 5: the file ends inside vertex 5.
    write("bad_truncated_binary.ply", full[:body_start + 5 * 12 + 4])

    tri_points = [(0.0, 0.0, 0.0), (1.0, 0.0, 0.0), (0.0, 1.0, 0.0)]
    write("bad_face_index_binary.ply",
          ply_header("binary_little_endian", 3, 2, "float") +
          ply_body("<", "f", tri_points, [(0, 1, 2), (0, 2, 7)]))

    write("bad_count.stl",
          stl_binary("binary STL: meshlit test, declares 13 of 12", cube_triangles(), declared=13))

    # OMFormat::Header: magic 'O' 'M', mesh type 'P', version byte, then n_vertices, n_faces,
    # n_edges (uint32 each). Version 0xff (7.31) is newer than any OpenMesh writes, so the
    # reader stops at the header without reading any chunk.
    write("bad_version.om", b"OMP\xff" + struct.pack("<3I", 3, 1, 3))

    for name in sorted(os.listdir(HERE)):
        if name.endswith(".stl") and open(os.path.join(HERE, name), "rb").read(5) == b"solid":
            check_ascii_stl_is_not_binary(name)


if __name__ == "__main__":
    main()
