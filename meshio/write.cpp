#include "meshio/write.hpp"

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <sstream>
#include <stdexcept>

#include <OpenMesh/Core/IO/MeshIO.hh>

#include "meshio/atomic_file.hpp"
#include "meshio/errors.hpp"
#include "meshio/read.hpp"

namespace meshlit {
namespace {

// The vertices a file is written with: the file's own (LoadedMesh::file_vertex_count of them,
// in its order; the loader's copies are written as the vertex they copy), then, where normals
// with creases are written, one more per extra group of a crease-split vertex (the slots past
// the file's vertices, normals.hpp).
struct OutVertices {
  const LoadedMesh& m;
  const FaceTable& t;
  const Normals<double>* n;  // null: no normals written

  bool by_slot() const { return n && !n->corner_slot.empty(); }
  std::size_t count() const { return by_slot() ? n->vertex.size() : m.file_vertex_count; }
  std::uint32_t of_corner(std::size_t c) const {
    return by_slot() ? n->corner_slot[c] : m.file_vertex[t.corner_vertex[c]];
  }
  const Vec3d& point(std::size_t i) const { return t.points[by_slot() ? n->slot_vertex[i] : i]; }
  const Vec3d& normal(std::size_t i) const { return n->vertex[i]; }  // file vertex i's, or slot i's
};

void write_obj(std::FILE* f, const OutVertices& out) {
  const LoadedMesh& m = out.m;
  const FaceTable& t = out.t;
  std::fprintf(f, "# written by meshlit\n");
  for (std::size_t v = 0; v < m.file_vertex_count; ++v) {
    const Vec3d& p = t.points[v];
    std::fprintf(f, "v %.17g %.17g %.17g\n", p[0], p[1], p[2]);
  }
  if (out.n)
    for (std::size_t i = 0; i < out.count(); ++i) {
      const Vec3d& vn = out.normal(i);
      std::fprintf(f, "vn %.9g %.9g %.9g\n", vn[0], vn[1], vn[2]);
    }
  for (std::size_t face = 0; face < t.face_count(); ++face) {
    std::fputc('f', f);
    for (std::uint32_t c = t.face_start[face]; c < t.face_start[face + 1]; ++c) {
      const unsigned long v = m.file_vertex[t.corner_vertex[c]] + 1ul;
      if (out.n)
        std::fprintf(f, " %lu//%lu", v, static_cast<unsigned long>(out.of_corner(c)) + 1);
      else
        std::fprintf(f, " %lu", v);
    }
    std::fputc('\n', f);
  }
}

void write_ply(std::FILE* f, const OutVertices& out) {
  const FaceTable& t = out.t;
  const std::size_t nv = out.count();
  std::fprintf(f,
               "ply\nformat binary_little_endian 1.0\ncomment written by meshlit\n"
               "element vertex %zu\nproperty double x\nproperty double y\nproperty double z\n",
               nv);
  if (out.n) std::fprintf(f, "property float nx\nproperty float ny\nproperty float nz\n");
  std::uint32_t largest = 0;
  for (std::size_t face = 0; face < t.face_count(); ++face)
    largest = std::max(largest, t.face_start[face + 1] - t.face_start[face]);
  const bool wide = largest > 255;  // uchar counts are what most readers expect; uint if needed
  std::fprintf(f, "element face %zu\nproperty list %s uint vertex_indices\nend_header\n",
               t.face_count(), wide ? "uint" : "uchar");
  static_assert(sizeof(double) == 8 && sizeof(float) == 4);
  const bool little = __BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__;
  auto put = [&](const void* p, std::size_t size) {
    unsigned char b[8];
    std::memcpy(b, p, size);
    if (!little) std::reverse(b, b + size);
    std::fwrite(b, 1, size, f);
  };
  for (std::size_t i = 0; i < nv; ++i) {
    const Vec3d& p = out.point(i);
    for (int k = 0; k < 3; ++k) put(&p[k], 8);
    if (out.n)
      for (int k = 0; k < 3; ++k) {
        const float x = float(out.normal(i)[k]);
        put(&x, 4);
      }
  }
  for (std::size_t face = 0; face < t.face_count(); ++face) {
    const std::uint32_t b = t.face_start[face], e = t.face_start[face + 1];
    if (wide) {
      const std::uint32_t count = e - b;
      put(&count, 4);
    } else {
      const unsigned char count = static_cast<unsigned char>(e - b);
      std::fwrite(&count, 1, 1, f);
    }
    for (std::uint32_t c = b; c < e; ++c) {
      const std::uint32_t v = out.of_corner(c);
      put(&v, 4);
    }
  }
}

// OFF has no normals: exactly the file's vertices and faces.
void write_off(std::FILE* f, const LoadedMesh& m, const FaceTable& t) {
  std::fprintf(f, "OFF\n%zu %zu 0\n", m.file_vertex_count, t.face_count());
  for (std::size_t v = 0; v < m.file_vertex_count; ++v) {
    const Vec3d& p = t.points[v];
    std::fprintf(f, "%.17g %.17g %.17g\n", p[0], p[1], p[2]);
  }
  for (std::size_t face = 0; face < t.face_count(); ++face) {
    std::fprintf(f, "%u", t.face_start[face + 1] - t.face_start[face]);
    for (std::uint32_t c = t.face_start[face]; c < t.face_start[face + 1]; ++c)
      std::fprintf(f, " %u", m.file_vertex[t.corner_vertex[c]]);
    std::fputc('\n', f);
  }
}

void write_stl(std::FILE* f, const FaceTable& t, const Normals<double>* n) {
  char header[80] = {};
  std::snprintf(header, sizeof header, "binary STL written by meshlit");
  std::fwrite(header, 1, 80, f);
  std::uint32_t count = 0;
  for (std::size_t face = 0; face < t.face_count(); ++face)
    count += t.face_start[face + 1] - t.face_start[face] - 2;
  std::fwrite(&count, 4, 1, f);
  for (std::size_t face = 0; face < t.face_count(); ++face) {
    const std::uint32_t b = t.face_start[face], e = t.face_start[face + 1];
    const Vec3d fn = n ? n->face[face] : Vec3d(0);
    for (std::uint32_t c = b + 1; c + 1 < e; ++c) {
      float rec[12];
      for (int k = 0; k < 3; ++k) rec[k] = float(fn[k]);
      const std::uint32_t tri[3] = {b, c, c + 1};
      for (int j = 0; j < 3; ++j)
        for (int k = 0; k < 3; ++k)
          rec[3 + 3 * j + k] = float(t.points[t.corner_vertex[tri[j]]][k]);
      std::fwrite(rec, 4, 12, f);
      const std::uint16_t attr = 0;
      std::fwrite(&attr, 2, 1, f);
    }
  }
}

}  // namespace

void write_mesh_file(const std::string& path, const LoadedMesh& m, const FaceTable& t,
                     const Normals<double>* n) {
  check_output(path);  // a device, FIFO or directory is refused before its extension is read
  const std::string ext = lowercase_extension(path);
  if (ext == "om") {
    AtomicFile out(path);  // refuses what cannot be an output before any work
    // OpenMesh writes into memory; its result and the stream are checked, then the bytes go
    // out through AtomicFile. Its "#bytes written" line on std::clog is kept off stderr.
    std::ostringstream bytes;
    bool ok = false;
    {
      std::ostringstream log;
      std::streambuf* const old = std::clog.rdbuf(log.rdbuf());
      try {
        ok = OpenMesh::IO::write_mesh(m.mesh, bytes, ".om", OpenMesh::IO::Options::Binary);
      } catch (...) {
        std::clog.rdbuf(old);
        throw;
      }
      std::clog.rdbuf(old);
    }
    if (!ok || !bytes) throw OutputError(path, "OpenMesh could not write the OM file");
    const std::string data = bytes.str();
    out.write(data.data(), data.size());
    out.commit();
    return;
  }
  if (ext != "obj" && ext != "ply" && ext != "off" && ext != "stl")
    throw InputError(path, "",
                     (ext.empty() ? std::string("no extension") : "cannot write '." + ext + "'") +
                         " (expected .obj .ply .off .stl .om)");
  // A programming error, checked in every build: normals from a table of the bare mesh would
  // give the loader's copies normals of their own, and crease slots past the file's vertices.
  if (m.file_vertex.size() != t.vertex_count() ||
      (n && t.file_vertex_count() != m.file_vertex_count))
    throw std::invalid_argument(
        "write_mesh_file: the table is not this mesh's (normals need face_table(LoadedMesh))");
  const OutVertices vertices{m, t, n};
  AtomicFile out(path);
  std::FILE* f = out.stream();  // every write's error is kept and reported by commit()
  if (ext == "obj") write_obj(f, vertices);
  if (ext == "ply") write_ply(f, vertices);
  if (ext == "off") write_off(f, m, t);
  if (ext == "stl") write_stl(f, t, n);
  out.commit();
}

LoadedMesh as_loaded(Mesh mesh, std::string name) {
  LoadedMesh m;
  m.path = std::move(name);
  m.format = "generated";
  m.mesh = std::move(mesh);
  m.file_vertex_count = m.mesh.n_vertices();
  m.file_vertex.resize(m.file_vertex_count);
  for (std::size_t i = 0; i < m.file_vertex.size(); ++i) m.file_vertex[i] = std::uint32_t(i);
  m.file_face.resize(m.mesh.n_faces());
  for (std::size_t i = 0; i < m.file_face.size(); ++i) m.file_face[i] = std::uint32_t(i);
  m.report.faces_in_file = m.mesh.n_faces();
  return m;
}

}  // namespace meshlit
