// OpenMesh's .om files, read by meshlit (see om_format.hpp for why not by OpenMesh).
//
// The layout, as OpenMesh 9.0 writes and reads it (OMFormat.hh, OMReader.cc), all little-endian:
//   header   'O' 'M', mesh type 'T'|'Q'|'P', version (major << 5 | minor), then uint32
//            n_vertices, n_faces, n_edges: 16 bytes;
//   chunks   each a uint16 chunk header: bit 1 named, bits 2-4 entity (0 vertex, 1 mesh,
//            2 face, 4 edge, 6 halfedge, 7 sentinel: the end), bits 5-8 type (0 position,
//            1 normal, 2 texture coordinate, 3 status, 4 colour, 6 custom, 7 topology), bit 9
//            signed, bit 10 float, bits 11-13 dimension - 1, bits 14-15 size (integers 8 << s
//            bits, floats 32 << s bits); a named chunk then has its name (a length byte and
//            the bytes); then one record per element of its entity;
//   data     positions: 3 floats or doubles a vertex; topology (versions >= 2.0): one integer
//            a vertex (its halfedge) and a face (its halfedge), three a halfedge (next, to
//            vertex, face; -1 for none); topology (versions < 2.0): per face its vertex
//            indices, preceded by a uint16 count in 'P' meshes; status: 4 bytes an element;
//            custom: (from version 2.2) the type's name, as a name, then a uint32 byte count
//            and the bytes.

#include "meshio/om_format.hpp"

#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "meshio/errors.hpp"

namespace meshlit::detail {
namespace {

constexpr unsigned version(unsigned major, unsigned minor) {
  return (major & 7u) << 5 | (minor & 31u);
}
constexpr unsigned kNewestVersion = version(2, 2);  // what OpenMesh 9.0 writes

enum Entity : unsigned { kVertex = 0, kMesh = 1, kFace = 2, kEdge = 4, kHalfedge = 6, kEnd = 7 };
enum Type : unsigned {
  kPosition = 0,
  kNormal = 1,
  kTexcoord = 2,
  kStatus = 3,
  kColor = 4,
  kCustom = 6,
  kTopology = 7
};

const char* entity_name(unsigned e) {
  switch (e) {
    case kVertex: return "vertex";
    case kMesh: return "mesh";
    case kFace: return "face";
    case kEdge: return "edge";
    case kHalfedge: return "halfedge";
    default: return "unknown";
  }
}

const char* type_name(unsigned t) {
  switch (t) {
    case kPosition: return "position";
    case kNormal: return "normal";
    case kTexcoord: return "texture coordinate";
    case kStatus: return "status";
    case kColor: return "colour";
    case kCustom: return "custom property";
    case kTopology: return "topology";
    default: return "unknown";
  }
}

std::string version_text(unsigned v) {
  return std::to_string(v >> 5) + "." + std::to_string(v & 31u);
}

class Bytes {
 public:
  Bytes(const std::string& bytes, const std::string& path) : data_(bytes), path_(path) {}

  std::size_t pos() const { return pos_; }
  std::size_t size() const { return data_.size(); }
  std::size_t left() const { return data_.size() - pos_; }

  [[noreturn]] void fail_at(std::size_t at, const std::string& cause) const {
    throw InputError(path_, "byte " + std::to_string(at), cause);
  }
  [[noreturn]] void fail(const std::string& place, const std::string& cause) const {
    throw InputError(path_, place, cause);
  }

  // `n` more bytes must be there for `what` (n may be anything a header makes up).
  void need(std::uint64_t n, const std::string& what) const {
    if (n > left())
      fail_at(pos_, what + " needs " + std::to_string(n) + " bytes but " +
                        (left() == 0 ? std::string("the file ends here")
                                     : "only " + std::to_string(left()) + " are left"));
  }

  // Unsigned little-endian integer of `width` bytes (1, 2, 4, 8); need() first.
  std::uint64_t uint(unsigned width) {
    std::uint64_t v = 0;
    for (unsigned i = 0; i < width; ++i)
      v |= std::uint64_t(static_cast<unsigned char>(data_[pos_ + i])) << (8 * i);
    pos_ += width;
    return v;
  }
  std::int64_t sint(unsigned width) {
    const std::uint64_t u = uint(width);
    if (width == 8) return static_cast<std::int64_t>(u);
    const std::uint64_t sign = std::uint64_t(1) << (8 * width - 1);
    return static_cast<std::int64_t>(u ^ sign) - static_cast<std::int64_t>(sign);
  }
  double real(unsigned width) {
    if (width == 4) {
      const std::uint32_t u = static_cast<std::uint32_t>(uint(4));
      float f;
      std::memcpy(&f, &u, 4);
      return f;
    }
    const std::uint64_t u = uint(8);
    double d;
    std::memcpy(&d, &u, 8);
    return d;
  }
  std::string text(std::size_t n) {
    std::string s = data_.substr(pos_, n);
    pos_ += n;
    return s;
  }
  void skip(std::size_t n) { pos_ += n; }

 private:
  const std::string& data_;
  const std::string& path_;
  std::size_t pos_ = 0;
};

struct ChunkHeader {
  bool named;
  unsigned entity, type, is_float, dim, bits;
};

ChunkHeader decode(std::uint64_t raw) {
  ChunkHeader h;
  h.named = (raw >> 1) & 1u;
  h.entity = (raw >> 2) & 7u;
  h.type = (raw >> 5) & 15u;
  h.is_float = (raw >> 10) & 1u;
  h.dim = unsigned((raw >> 11) & 7u) + 1;
  h.bits = (raw >> 14) & 3u;
  return h;
}

}  // namespace

void read_om_bytes(const std::string& bytes, MeshBuilder& b) {
  Bytes in(bytes, b.path());
  if (bytes.size() < 16)
    in.fail("header", "the file has " + std::to_string(bytes.size()) +
                          " bytes, fewer than the 16 of an OM header");
  if (bytes[0] != 'O' || bytes[1] != 'M')
    in.fail("header", "not an OM file: it does not start with 'OM'");
  const char mesh_type = bytes[2];
  if (mesh_type != 'T' && mesh_type != 'Q' && mesh_type != 'P')
    in.fail("header", "mesh type byte " + std::to_string(static_cast<unsigned char>(mesh_type)) +
                          " is none of 'T', 'Q', 'P'");
  const unsigned ver = static_cast<unsigned char>(bytes[3]);
  if (ver > kNewestVersion)
    in.fail("header", "format version " + version_text(ver) + " is newer than " +
                          version_text(kNewestVersion) + ", the newest OpenMesh 9.0 writes");
  const bool halfedges = ver >= version(2, 0);
  in.skip(4);
  const std::uint64_t nv = in.uint(4), nf = in.uint(4), ne = in.uint(4), nh = 2 * ne;

  // Counts against the file's size, before anything is allocated: a vertex takes at least 12
  // bytes of position, a face at least 1 byte of topology (3 in 1.x files), an edge 6 bytes.
  const std::uint64_t body = in.left();
  auto bound = [&](std::uint64_t count, std::uint64_t bytes_each, const char* what) {
    if (count * bytes_each > body)
      in.fail("header", "declares " + std::to_string(count) + " " + what + ", which need at least " +
                            std::to_string(count * bytes_each) + " bytes, but the file has " +
                            std::to_string(body) + " after its header");
  };
  bound(nv, 12, "vertices");
  bound(nf, halfedges ? 1 : 3, "faces");
  if (halfedges) bound(ne, 6, "edges");
  // The memory check, before anything per vertex or per face is allocated here: a count the
  // bytes can hold may still be more than the machine can.
  b.reserve(nv, nf);

  std::vector<Vec3d> points;
  bool have_points = false, have_halfedges = false, have_faces = false;
  std::vector<std::int64_t> next, to, face;  // per halfedge
  std::vector<std::int64_t> face_halfedge;   // per face (2.x)
  // 1.x: the faces' vertex indices are not kept but read again from the file when the faces
  // are built (where their chunk starts, and the indices' width). Kept as one vector a face,
  // they took 19.5 times the file (60 MB, 20M one-byte-index faces: 1.17 GB) before the
  // memory check; read twice, they take nothing.
  std::size_t faces_at = 0;
  unsigned faces_width = 0;
  // One 1.x face from `from` into `idx`, its indices checked against the vertex count.
  auto read_face = [&](Bytes& from, std::size_t f, unsigned width,
                       std::vector<std::uint32_t>& idx) {
    std::uint64_t n = mesh_type == 'T' ? 3 : 4;
    if (mesh_type == 'P') {
      from.need(2, "face " + std::to_string(f) + "'s vertex count");
      n = from.uint(2);
    }
    from.need(n * width,
              "face " + std::to_string(f) + "'s " + std::to_string(n) + " vertex indices");
    idx.resize(n);
    for (std::uint32_t& v : idx) {
      const std::uint64_t i = from.uint(width);
      if (i >= nv)
        from.fail("face " + std::to_string(f), "face refers to vertex " + std::to_string(i) +
                                                 " but the file has " + std::to_string(nv) +
                                                 " vertices");
      v = static_cast<std::uint32_t>(i);
    }
  };
  std::vector<std::uint32_t> idx;

  while (in.left() > 0) {
    const std::size_t at = in.pos();
    in.need(2, "a chunk header");
    const ChunkHeader h = decode(in.uint(2));
    if (h.named) {
      in.need(1, "the chunk's name");
      const std::size_t len = in.uint(1);
      in.need(len, "the chunk's name");
      in.skip(len);
    }
    if (h.entity == kEnd) break;  // OpenMesh stops reading here too
    std::uint64_t count = 0;
    switch (h.entity) {
      case kVertex: count = nv; break;
      case kFace: count = nf; break;
      case kEdge: count = ne; break;
      case kHalfedge: count = nh; break;
      case kMesh: count = 1; break;
      default:
        in.fail_at(at, "chunk for entity " + std::to_string(h.entity) +
                           ", which the OM format does not have");
    }
    const std::string what = std::string("the ") + entity_name(h.entity) + " " + type_name(h.type) +
                             " chunk (" + std::to_string(count) + " elements)";
    const unsigned int_width = 1u << h.bits;  // integer records: 1, 2, 4 or 8 bytes

    if (h.type == kCustom) {
      if (ver >= version(2, 2)) {
        in.need(1, what + ": its type name");
        const std::size_t len = in.uint(1);
        in.need(len, what + ": its type name");
        in.skip(len);
      }
      in.need(4, what + ": its byte count");
      const std::uint64_t n = in.uint(4);
      in.need(n, what);
      in.skip(n);
      continue;
    }
    if (h.type == kPosition) {
      if (h.entity != kVertex) in.fail_at(at, what + ": positions belong to vertices");
      if (have_points) in.fail_at(at, "a second vertex position chunk");
      if (h.dim != 3 || !h.is_float || h.bits > 1)
        in.fail_at(at, what + ": positions of " + std::to_string(h.dim) + " " +
                           (h.is_float ? "floating-point" : "integer") + " coordinates of " +
                           std::to_string(h.is_float ? 32u << h.bits : 8u << h.bits) +
                           " bits (meshlit reads 3 floats or 3 doubles a vertex)");
      const unsigned w = h.bits == 0 ? 4 : 8;
      in.need(count * 3 * w, what);
      points.resize(count);
      for (Vec3d& p : points)
        for (int k = 0; k < 3; ++k) p[k] = in.real(w);
      have_points = true;
      continue;
    }
    if (h.type == kTopology) {
      if (h.entity == kVertex) {
        // Each vertex's outgoing halfedge: meshlit rebuilds it, but the values must fit.
        in.need(count * int_width, what);
        for (std::uint64_t v = 0; v < count; ++v) {
          const std::int64_t he = in.sint(int_width);
          if (halfedges && (he < -1 || he >= std::int64_t(nh)))
            in.fail("vertex " + std::to_string(v),
                    "its halfedge " + std::to_string(he) + " is not one of the file's " +
                        std::to_string(nh) + " halfedges");
        }
        continue;
      }
      if (h.entity == kHalfedge) {
        if (!halfedges) in.fail_at(at, what + " in a version " + version_text(ver) + " file");
        if (have_halfedges) in.fail_at(at, "a second halfedge topology chunk");
        in.need(count * 3 * int_width, what);
        next.resize(count);
        to.resize(count);
        face.resize(count);
        for (std::uint64_t i = 0; i < count; ++i) {
          next[i] = in.sint(int_width);
          to[i] = in.sint(int_width);
          face[i] = in.sint(int_width);
          const std::string place = "halfedge " + std::to_string(i);
          if (next[i] < -1 || next[i] >= std::int64_t(nh))
            in.fail(place, "its next halfedge " + std::to_string(next[i]) +
                               " is not one of the file's " + std::to_string(nh) + " halfedges");
          if (to[i] < -1 || to[i] >= std::int64_t(nv))
            in.fail(place, "it points to vertex " + std::to_string(to[i]) + " but the file has " +
                               std::to_string(nv) + " vertices");
          if (face[i] < -1 || face[i] >= std::int64_t(nf))
            in.fail(place, "it borders face " + std::to_string(face[i]) + " but the file has " +
                               std::to_string(nf) + " faces");
        }
        have_halfedges = true;
        continue;
      }
      if (h.entity == kFace) {
        if (have_faces) in.fail_at(at, "a second face topology chunk");
        if (halfedges) {
          in.need(count * int_width, what);
          face_halfedge.resize(count);
          for (std::uint64_t f = 0; f < count; ++f) {
            face_halfedge[f] = in.sint(int_width);
            if (face_halfedge[f] < 0 || face_halfedge[f] >= std::int64_t(nh))
              in.fail("face " + std::to_string(f),
                      "its halfedge " + std::to_string(face_halfedge[f]) +
                          " is not one of the file's " + std::to_string(nh) + " halfedges");
          }
        } else {
          faces_at = in.pos();
          faces_width = int_width;
          for (std::uint64_t f = 0; f < count; ++f) read_face(in, f, int_width, idx);
        }
        have_faces = true;
        continue;
      }
      in.fail_at(at, what + ": the OM format has no such chunk");
    }
    // Attributes meshlit does not use: their records must be there, then they are skipped.
    std::uint64_t each = 0;
    if (h.type == kStatus) {
      each = 4;
    } else if (h.type == kNormal || h.type == kTexcoord || h.type == kColor) {
      if (h.is_float && h.bits > 2) in.fail_at(at, what + ": floating-point size code 3");
      each = std::uint64_t(h.dim) * (h.is_float ? 4u << h.bits : int_width);
    } else {
      in.fail_at(at, "chunk of type " + std::to_string(h.type) +
                         ", which the OM format does not have");
    }
    in.need(count * each, what);
    in.skip(count * each);
  }

  if (nv > 0 && !have_points)
    in.fail("", "the header declares " + std::to_string(nv) +
                    " vertices but the file has no vertex positions");
  if (nf > 0 && !have_faces)
    in.fail("", "the header declares " + std::to_string(nf) +
                    " faces but the file has no face topology");
  if (nf > 0 && halfedges && !have_halfedges)
    in.fail("", "the file's faces refer to halfedges but it has no halfedge topology");

  for (std::size_t i = 0; i < points.size(); ++i)
    b.add_vertex(points[i][0], points[i][1], points[i][2], Place{0, i, "vertex"});
  Bytes again(bytes, b.path());  // 1.x: the face chunk, read again
  again.skip(faces_at);
  std::vector<char> seen(halfedges ? nh : 0, 0);
  for (std::size_t f = 0; f < nf; ++f) {
    const Place place{0, f, "face"};
    if (halfedges) {
      // The face is the to-vertices of its halfedge cycle, from its own halfedge on (as
      // OpenMesh lists a face's vertices); every halfedge on the way must border this face,
      // and the walk must come back to where it started before it uses any halfedge twice.
      idx.clear();
      const std::int64_t start = face_halfedge[f];
      std::int64_t he = start;
      do {
        const std::string where = "face " + std::to_string(f);
        if (face[he] != std::int64_t(f))
          in.fail(where, "its halfedge cycle reaches halfedge " + std::to_string(he) +
                             ", which borders " +
                             (face[he] < 0 ? std::string("no face")
                                           : "face " + std::to_string(face[he])));
        if (seen[he])
          in.fail(where, "its halfedge cycle does not close: halfedge " + std::to_string(he) +
                             " is reached twice");
        if (to[he] < 0) in.fail(where, "halfedge " + std::to_string(he) + " points to no vertex");
        seen[he] = 1;
        idx.push_back(static_cast<std::uint32_t>(to[he]));
        he = next[he];
        if (he < 0)
          in.fail(where, "its halfedge cycle ends: a halfedge on it has no next halfedge");
      } while (he != start);
      b.add_face(idx.data(), idx.size(), place);
    } else {
      read_face(again, f, faces_width, idx);
      b.add_face(idx.data(), idx.size(), place);
    }
  }
  b.finish();
}

}  // namespace meshlit::detail
