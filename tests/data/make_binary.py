#!/usr/bin/env python3
"""Writes the binary (and CRLF) test files of meshlit's read_test next to this script.

Run it again after changing it: `python3 tests/data/make_binary.py`. Standard library only;
the output is the same on every machine (explicit byte orders, no timestamps).

  ok_cube_binary_le.ply   the cube of ok_cube.obj, binary little-endian, float x y z
  ok_cube_binary_be.ply   the same, binary big-endian, double x y z
  ok_cube_binary_be_float.ply  the same, binary big-endian, float32 x y z, uint8/int32 lists
  ok_cube_binary.stl      the 12 triangles of ok_cube_ascii.stl, binary
  obj_crlf.obj            obj_features.obj with CRLF line endings
  obj_cr.obj              obj_features.obj with old Mac line endings (CR only)
  bad_truncated_binary.ply  binary PLY whose body ends inside vertex 5
  bad_face_index_binary.ply binary PLY whose face 1 names vertex 7 of 3
  bad_count.stl           binary STL declaring 13 triangles but holding 12
  bad_binary_stl_solid_header.stl  the same with a header starting "solid" (neither binary
                          nor ASCII)
  bad_version.om          an OM header ('OM', 'P') with a version no OpenMesh supports
  ok_cube.om              the cube as OpenMesh 9.0 writes it (version 2.2: double positions,
                          halfedge, vertex and face topology in 8-bit integers)
  ok_cube_attributes.om   the same with what meshlit skips: named custom properties (vertex,
                          mesh), vertex normals, face colours, vertex status
  ok_cube_v1.om           the cube in the 1.x layout: faces as vertex index lists
  bad_om_*.om             the cube with one thing broken each (write_om_files says which)
  ok_cube_binary.vtk      the cube as binary legacy VTK (big-endian float points, int cells)
  bad_vtk_binary_*.vtk    the same broken: cut inside POLYGONS, a cell larger than the list,
                          a point count of 10^9 on a 200-byte body
  ok_cube_*.vtp           the cube as XML PolyData: inline base64 zlib-compressed, appended raw
  bad_vtp_*.vtp           a base64 block shorter than its header says, 10^9 points or polygons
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


def stl_binary(header_text, triangles, declared=None, solid_header=False):
    header = header_text.encode("ascii")
    assert solid_header == header.startswith(b"solid") and len(header) <= 80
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



# ---------------------------------------------------------------- OpenMesh's .om format
# As OpenMesh 9.0 writes it (see meshio/om_format.cpp): a 16-byte header, then chunks, each a
# uint16 header (bit 1 named, bits 2-4 entity, 5-8 type, 9 signed, 10 float, 11-13 dim - 1,
# 14-15 size), then one record per element; entity 7 ends the file.
OM_VERTEX, OM_MESH, OM_FACE, OM_HALFEDGE, OM_END = 0, 1, 2, 6, 7
OM_POS, OM_NORMAL, OM_STATUS, OM_COLOR, OM_CUSTOM, OM_TOPOLOGY = 0, 1, 3, 4, 6, 7


def om_chunk(entity, kind, signed=1, is_float=1, dim=3, bits=0, name=None):
    raw = (entity << 2) | (kind << 5) | (signed << 9) | (is_float << 10) | ((dim - 1) << 11) | (bits << 14)
    out = struct.pack("<H", raw | (2 if name is not None else 0))
    if name is not None:
        out += struct.pack("<B", len(name)) + name.encode("ascii")
    return out


def om_halfedges(faces):
    """OpenMesh's halfedge arrays for `faces`: halfedge 2e and 2e+1 are edge e's two sides.
    Returns (to_vertex, next, face, face_halfedge) per halfedge and per face; a face's halfedge
    ends at its first vertex, so that its vertices are listed from the first on."""
    edge_of, to, nxt, fc = {}, [], [], []
    def halfedge(a, b):
        if (a, b) not in edge_of:
            e = len(to) // 2
            edge_of[(a, b)], edge_of[(b, a)] = 2 * e, 2 * e + 1
            to.extend([b, a])
            nxt.extend([-1, -1])
            fc.extend([-1, -1])
        return edge_of[(a, b)]
    face_halfedge = []
    for f, face in enumerate(faces):
        hs = [halfedge(face[i], face[(i + 1) % len(face)]) for i in range(len(face))]
        for i, h in enumerate(hs):
            nxt[h], fc[h] = hs[(i + 1) % len(hs)], f
        face_halfedge.append(hs[-1])
    # Boundary halfedges (none on the cube) would need their own next; leave them -1.
    return to, nxt, fc, face_halfedge


def om_cube(version=0x42, attributes=False, edit=None):
    """The cube as an OM file; `edit(parts)` may change the dict of its pieces first."""
    to, nxt, fc, fh = om_halfedges(CUBE_QUADS)
    vertex_halfedge = [next(h ^ 1 for h in range(len(to)) if to[h] == v) for v in range(8)]
    p = {
        "header": b"OMP" + bytes([version]) + struct.pack("<3I", 8, len(CUBE_QUADS), len(to) // 2),
        "positions": om_chunk(OM_VERTEX, OM_POS, bits=1) +
                     b"".join(struct.pack("<3d", *q) for q in CUBE_POINTS),
        "halfedges": om_chunk(OM_HALFEDGE, OM_TOPOLOGY) +
                     b"".join(struct.pack("<3b", nxt[h], to[h], fc[h]) for h in range(len(to))),
        "vertices": om_chunk(OM_VERTEX, OM_TOPOLOGY, dim=1) + struct.pack("<8b", *vertex_halfedge),
        "faces": om_chunk(OM_FACE, OM_TOPOLOGY, dim=1) + struct.pack("<6b", *fh),
        "extra": b"",
        "end": om_chunk(OM_END, 0, signed=0, is_float=0, dim=1),
    }
    if attributes:
        p["extra"] = (
            om_chunk(OM_VERTEX, OM_NORMAL, bits=0) + struct.pack("<24f", *([0.0, 0.0, 1.0] * 8)) +
            om_chunk(OM_FACE, OM_COLOR, signed=0, is_float=0) + bytes(range(18)) +
            om_chunk(OM_VERTEX, OM_STATUS, signed=0, is_float=0, dim=1) + bytes(32) +
            om_chunk(OM_VERTEX, OM_CUSTOM, name="vfloat") + b"\x05float" +
            struct.pack("<I", 32) + struct.pack("<8f", *range(8)) +
            om_chunk(OM_MESH, OM_CUSTOM, name="mint") + b"\x07int32_t" + struct.pack("<Ii", 4, 7))
    if edit:
        edit(p)
    return b"".join(p[k] for k in ("header", "positions", "halfedges", "vertices", "faces",
                                    "extra", "end"))


def om_cube_v1():
    """Version 1.2: no halfedges; faces as a uint16 count and 32-bit vertex indices."""
    faces = b"".join(struct.pack("<H4I", 4, *q) for q in CUBE_QUADS)
    return (b"OMP" + bytes([0x22]) + struct.pack("<3I", 8, 6, 12) +
            om_chunk(OM_VERTEX, OM_POS, bits=1) + b"".join(struct.pack("<3d", *q) for q in CUBE_POINTS) +
            om_chunk(OM_FACE, OM_TOPOLOGY, signed=0, is_float=0, dim=1, bits=2) + faces +
            om_chunk(OM_END, 0, signed=0, is_float=0, dim=1))


def write_om_files():
    write("ok_cube.om", om_cube())
    write("ok_cube_attributes.om", om_cube(attributes=True))
    write("ok_cube_v1.om", om_cube_v1())
    good = om_cube()

    def header_counts(nv, nf, ne):
        return lambda p: p.update(header=p["header"][:4] + struct.pack("<3I", nv, nf, ne))

    def halfedge_field(h, field, value):  # field 0 next, 1 to-vertex, 2 face
        def edit(p):
            b = bytearray(p["halfedges"])
            b[2 + 3 * h + field] = value & 0xFF
            p["halfedges"] = bytes(b)
        return edit

    def face_halfedge(f, value):
        def edit(p):
            b = bytearray(p["faces"])
            b[2 + f] = value & 0xFF
            p["faces"] = bytes(b)
        return edit

    to, nxt, fc, fh = om_halfedges(CUBE_QUADS)
    # The file ends inside the positions (vertex 5 of 8).
    write("bad_om_truncated_positions.om", good[:16 + 2 + 5 * 24 + 4])
    # 2^31 - 1 vertices declared in a 304-byte file: refused before anything is allocated.
    write("bad_om_huge_vertex_count.om", om_cube(edit=header_counts(0x7FFFFFFF, 6, 12)))
    # A custom chunk whose byte count runs past the end of the file.
    write("bad_om_chunk_past_end.om", om_cube(edit=lambda p: p.update(
        extra=om_chunk(OM_VERTEX, OM_CUSTOM, name="v") + b"\x05float" + struct.pack("<I", 1 << 30))))
    # A chunk for entity 3, which the format does not have.
    write("bad_om_unknown_entity.om", om_cube(edit=lambda p: p.update(
        extra=om_chunk(3, OM_STATUS, dim=1) + bytes(8))))
    # Face 2's halfedge is 100 of 24.
    write("bad_om_face_halfedge_range.om", om_cube(edit=face_halfedge(2, 100)))
    # Halfedge 5's next is 99 of 24 (OpenMesh wrote after free on such files).
    write("bad_om_next_range.om", om_cube(edit=halfedge_field(5, 0, 99)))
    # Halfedge 4 points to vertex 50 of 8.
    write("bad_om_to_vertex_range.om", om_cube(edit=halfedge_field(4, 1, 50)))
    # Face 0's cycle h0 -> h1 -> h2 -> h1: it never comes back to h0.
    f0 = [fh[0]]
    while nxt[f0[-1]] != fh[0]:
        f0.append(nxt[f0[-1]])
    write("bad_om_open_cycle.om", om_cube(edit=halfedge_field(f0[2], 0, f0[1])))
    # Face 0's cycle steps onto a halfedge of face 1.
    h_of_face1 = fh[1]
    write("bad_om_cycle_other_face.om", om_cube(edit=halfedge_field(f0[1], 0, h_of_face1)))
    # Faces declared, no face topology chunk.
    write("bad_om_no_faces_chunk.om", om_cube(edit=lambda p: p.update(faces=b"")))
    # Positions of 2 dimensions.
    write("bad_om_positions_2d.om", om_cube(edit=lambda p: p.update(
        positions=om_chunk(OM_VERTEX, OM_POS, dim=2, bits=1) + p["positions"][2:])))
    # A NaN coordinate (vertex 3's y).
    write("bad_om_nan.om", om_cube(edit=lambda p: p.update(
        positions=p["positions"][:2 + 3 * 24 + 8] + struct.pack("<d", float("nan")) +
        p["positions"][2 + 3 * 24 + 16:])))
    # 1.x faces: face 4 names vertex 8 of 8.
    v1 = bytearray(om_cube_v1())
    face4_index0 = 16 + 2 + 8 * 24 + 2 + 4 * 18 + 2
    v1[face4_index0:face4_index0 + 4] = struct.pack("<I", 8)
    write("bad_om_v1_index_range.om", bytes(v1))



# ---------------------------------------------------------------- VTK legacy binary and XML
def vtk_binary(points=CUBE_POINTS, faces=CUBE_QUADS, declared_points=None, cells=None):
    """Binary legacy VTK 3.0: big-endian float32 points, POLYGONS as big-endian int32s."""
    n = len(points) if declared_points is None else declared_points
    if cells is None:
        cells = [v for f in faces for v in (len(f),) + tuple(f)]
    return (b"# vtk DataFile Version 3.0\nmeshlit test, written by make_binary.py\nBINARY\n"
            b"DATASET POLYDATA\nPOINTS %d float\n" % n +
            b"".join(struct.pack(">3f", *p) for p in points) +
            b"\nPOLYGONS %d %d\n" % (len(faces), len(cells)) +
            struct.pack(">%di" % len(cells), *cells) + b"\n")


def vtp(body_points, body_conn, body_offsets, n_points=8, n_polys=6, compressor=None,
        extra_root=""):
    """XML PolyData with the three arrays given as (format, text) and the rest around them."""
    comp = ' compressor="%s"' % compressor if compressor else ""
    def array(typ, name, comps, fmt_text, offset=None):
        fmt, text = fmt_text
        attrs = 'type="%s" Name="%s"%s format="%s"' % (
            typ, name, ' NumberOfComponents="%d"' % comps if comps else "", fmt)
        if fmt == "appended":
            return "        <DataArray %s offset=\"%d\"/>\n" % (attrs, text)
        return "        <DataArray %s>\n          %s\n        </DataArray>\n" % (attrs, text)
    return ('<?xml version="1.0"?>\n<!-- meshlit test, written by make_binary.py -->\n'
            '<VTKFile type="PolyData" version="1.0" byte_order="LittleEndian" header_type="UInt32"%s%s>\n'
            '  <PolyData>\n    <Piece NumberOfPoints="%d" NumberOfPolys="%d">\n      <Points>\n%s'
            '      </Points>\n      <Polys>\n%s%s      </Polys>\n    </Piece>\n  </PolyData>\n'
            % (comp, extra_root, n_points, n_polys, array("Float32", "Points", 3, body_points),
               array("Int32", "connectivity", 0, body_conn), array("Int32", "offsets", 0, body_offsets)))


def write_vtk_files():
    import base64
    import zlib
    write("ok_cube_binary.vtk", vtk_binary())
    full = vtk_binary()
    write("bad_vtk_binary_truncated_polygons.vtk", full[:full.index(b"POLYGONS") + 12 + 40])
    cells = [v for f in CUBE_QUADS for v in (len(f),) + tuple(f)]
    cells[5] = 100  # the second cell claims 100 points
    write("bad_vtk_binary_cell_too_big.vtk", vtk_binary(cells=cells))
    write("bad_vtk_binary_huge_count.vtk", vtk_binary(declared_points=10 ** 9))

    pts = struct.pack("<24f", *[c for p in CUBE_POINTS for c in p])
    conn = struct.pack("<24i", *[v for f in CUBE_QUADS for v in f])
    offs = struct.pack("<6i", *range(4, 25, 4))

    def b64_plain(data):
        return ("binary", base64.b64encode(struct.pack("<I", len(data)) + data).decode())

    def b64_zlib(data):
        z = zlib.compress(data, 9)
        header = struct.pack("<4I", 1, 1 << 15, len(data), len(z))
        return ("binary", base64.b64encode(header).decode() + base64.b64encode(z).decode())

    write("ok_cube_binary.vtp", vtp(b64_zlib(pts), b64_zlib(conn), b64_zlib(offs),
                                    compressor="vtkZLibDataCompressor").encode() +
          b"</VTKFile>\n")
    appended = b"".join(struct.pack("<I", len(d)) + d for d in (pts, conn, offs))
    write("ok_cube_appended.vtp",
          vtp(("appended", 0), ("appended", 4 + len(pts)), ("appended", 8 + len(pts) + len(conn))).encode() +
          b'  <AppendedData encoding="raw">\n   _' + appended + b"\n  </AppendedData>\n</VTKFile>\n")
    # The connectivity's header says 96 bytes; its base64 holds 64 (VTK invented the rest).
    short_conn = ("binary", base64.b64encode(struct.pack("<I", len(conn)) + conn[:64]).decode())
    write("bad_vtp_short_base64.vtp", vtp(b64_plain(pts), short_conn, b64_plain(offs)).encode() +
          b"</VTKFile>\n")
    write("bad_vtp_huge_point_count.vtp", vtp(b64_plain(pts), b64_plain(conn), b64_plain(offs),
                                              n_points=10 ** 9).encode() + b"</VTKFile>\n")
    write("bad_vtp_huge_polygon_count.vtp", vtp(b64_plain(pts), b64_plain(conn), b64_plain(offs),
                                                n_polys=10 ** 9).encode() + b"</VTKFile>\n")
    # Offsets that claim 10^9 connectivity values (VTK allocated them before reading).
    big_offs = struct.pack("<6i", 4, 8, 12, 16, 20, 10 ** 9)
    write("bad_vtp_offset_beyond_connectivity.vtp",
          vtp(b64_zlib(pts), b64_zlib(conn), b64_zlib(big_offs),
              compressor="vtkZLibDataCompressor").encode() + b"</VTKFile>\n")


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
    write("obj_cr.obj", text.replace(b"\n", b"\r"))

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
    # Some writers start a binary STL's header with "solid": with a wrong count it is neither
    # binary STL (the size) nor ASCII STL (no 'facet' after the first line).
    write("bad_binary_stl_solid_header.stl",
          stl_binary("solid meshlit test: binary, declares 13 of 12", cube_triangles(),
                     declared=13, solid_header=True))

    # OMFormat::Header: magic 'O' 'M', mesh type 'P', version byte, then n_vertices, n_faces,
    # n_edges (uint32 each). Version 0xff (7.31) is newer than any OpenMesh writes, so the
    # reader stops at the header without reading any chunk.
    write("bad_version.om", b"OMP\xff" + struct.pack("<3I", 3, 1, 3))
    write_om_files()
    write_vtk_files()

    for name in sorted(os.listdir(HERE)):
        if name.endswith(".stl") and open(os.path.join(HERE, name), "rb").read(5) == b"solid":
            check_ascii_stl_is_not_binary(name)


if __name__ == "__main__":
    main()
