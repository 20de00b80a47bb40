// meshlit's PLY parser: ASCII, binary little- and big-endian, any element and property
// types; the vertex element's x y z (and nx ny nz) and the face element's vertex_indices.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <OpenMesh/Core/Utils/Endian.hh>

#include "meshio/parsers.hpp"
#include "meshio/text_cursor.hpp"

namespace meshlit::detail {
namespace {

enum class PlyType { i8, u8, i16, u16, i32, u32, f32, f64 };

bool ply_type(std::string_view s, PlyType& t) {
  static const std::pair<const char*, PlyType> names[] = {
      {"char", PlyType::i8},    {"int8", PlyType::i8},     {"uchar", PlyType::u8},
      {"uint8", PlyType::u8},   {"short", PlyType::i16},   {"int16", PlyType::i16},
      {"ushort", PlyType::u16}, {"uint16", PlyType::u16},  {"int", PlyType::i32},
      {"int32", PlyType::i32},  {"uint", PlyType::u32},    {"uint32", PlyType::u32},
      {"float", PlyType::f32},  {"float32", PlyType::f32}, {"double", PlyType::f64},
      {"float64", PlyType::f64}};
  for (auto& [n, v] : names)
    if (s == n) {
      t = v;
      return true;
    }
  return false;
}

std::size_t ply_size(PlyType t) {
  switch (t) {
    case PlyType::i8:
    case PlyType::u8:
      return 1;
    case PlyType::i16:
    case PlyType::u16:
      return 2;
    case PlyType::i32:
    case PlyType::u32:
    case PlyType::f32:
      return 4;
    case PlyType::f64:
      return 8;
  }
  return 0;
}

struct PlyProperty {
  std::string name;
  bool is_list = false;
  PlyType count_type = PlyType::u8, type = PlyType::f32;
};
struct PlyElement {
  std::string name;
  std::size_t count = 0;
  std::vector<PlyProperty> props;
  std::vector<std::string> read_names;  // its properties meshlit reads (x ... vertex_index), seen
};

// Reads binary values of PLY types with the file's byte order, bounds-checked.
class PlyBinary {
 public:
  PlyBinary(const char* p, const char* end, bool big_endian, const std::string& path)
      : p_(p),
        end_(end),
        swap_(big_endian != (OpenMesh::Endian::local() == OpenMesh::Endian::MSB)),
        path_(path) {}

  double value(PlyType t, const char* element, std::size_t index) {
    const std::size_t n = ply_size(t);
    if (std::size_t(end_ - p_) < n)
      throw InputError(
          path_, std::string(element) + " " + std::to_string(index),
          "truncated binary PLY: file ends inside the " + std::string(element) + " data");
    unsigned char b[8];
    std::memcpy(b, p_, n);
    p_ += n;
    if (swap_) std::reverse(b, b + n);
    switch (t) {
      case PlyType::i8:
        return static_cast<std::int8_t>(b[0]);
      case PlyType::u8:
        return b[0];
      case PlyType::i16:
        return load<std::int16_t>(b);
      case PlyType::u16:
        return load<std::uint16_t>(b);
      case PlyType::i32:
        return load<std::int32_t>(b);
      case PlyType::u32:
        return load<std::uint32_t>(b);
      case PlyType::f32:
        return load<float>(b);
      case PlyType::f64:
        return load<double>(b);
    }
    return 0;
  }
  bool at_end() const { return p_ == end_; }
  std::size_t left() const { return std::size_t(end_ - p_); }
  bool swapped() const { return swap_; }
  // The next n bytes, for the caller to decode.
  const char* take(std::size_t n, const char* element, std::size_t index) {
    if (std::size_t(end_ - p_) < n)
      throw InputError(
          path_, std::string(element) + " " + std::to_string(index),
          "truncated binary PLY: file ends inside the " + std::string(element) + " data");
    const char* p = p_;
    p_ += n;
    return p;
  }

 private:
  template <class T>
  static double load(const unsigned char* b) {
    T v;
    std::memcpy(&v, b, sizeof v);
    return static_cast<double>(v);
  }
  const char* p_;
  const char* end_;
  bool swap_;
  const std::string& path_;
};

}  // namespace

void read_ply(const std::string& bytes, MeshBuilder& b, LoadedMesh& out) {
  TextCursor c(bytes, b.path());
  if (!c.next_line() || c.word() != "ply") c.fail("not a PLY file: the first line is not 'ply'");
  std::string format;
  std::vector<PlyElement> elements;
  bool header_done = false;
  while (c.next_line()) {
    if (c.at_line_end(false)) continue;
    std::string_view kw = c.word();
    if (kw == "format") {
      format = std::string(c.word());
      if (format != "ascii" && format != "binary_little_endian" && format != "binary_big_endian")
        c.fail("unknown PLY format '" + format + "'");
      std::string_view version = c.word();
      if (version != "1.0") c.fail("unsupported PLY version '" + std::string(version) + "'");
    } else if (kw == "comment" || kw == "obj_info") {
    } else if (kw == "element") {
      PlyElement e;
      e.name = std::string(c.word());
      long long n = c.integer("the element count");
      if (n < 0 || std::size_t(n) > bytes.size())
        c.fail("element count " + std::to_string(n) + " is impossible for this file size");
      e.count = std::size_t(n);
      elements.push_back(std::move(e));
    } else if (kw == "property") {
      if (elements.empty()) c.fail("'property' before any 'element'");
      PlyProperty p;
      std::string_view t = c.word();
      if (t == "list") {
        p.is_list = true;
        if (!ply_type(c.word(), p.count_type)) c.fail("unknown PLY list count type");
        if (p.count_type == PlyType::f32 || p.count_type == PlyType::f64)
          c.fail("a PLY list count must be an integer type");
        t = c.word();
      }
      if (!ply_type(t, p.type)) c.fail("unknown PLY property type '" + std::string(t) + "'");
      p.name = std::string(c.word());
      if (p.name.empty()) c.fail("property without a name");
      // A property meshlit reads, named twice: only one of them was read (the first x, the
      // last index list). Others (a second "red") lose nothing. Each name is looked for among
      // the element's properties only while the read ones are few: no quadratic header.
      static const char* kRead[8] = {"x", "y", "z", "nx", "ny", "nz", "vertex_indices", "vertex_index"};
      if (std::find(std::begin(kRead), std::end(kRead), p.name) != std::end(kRead)) {
        for (const std::string& q : elements.back().read_names)
          if (q == p.name)
            c.fail("a second property '" + p.name + "' in element '" + elements.back().name + "'");
        elements.back().read_names.push_back(p.name);
      }
      elements.back().props.push_back(std::move(p));
    } else if (kw == "end_header") {
      header_done = true;
      break;
    } else {
      c.fail("unexpected '" + std::string(kw) + "' in the PLY header");
    }
  }
  if (!header_done) c.fail("truncated PLY: no 'end_header'");
  if (format.empty()) c.fail("PLY header has no 'format' line");

  const PlyElement* vertex_el = nullptr;
  const PlyElement* face_el = nullptr;
  const PlyElement* strip_el = nullptr;  // "tristrips", as MeshLab and the Stanford files have it
  for (const PlyElement& e : elements) {
    for (auto [name, el] : {std::pair{"vertex", &vertex_el}, std::pair{"face", &face_el},
                            std::pair{"tristrips", &strip_el}}) {
      if (e.name != name) continue;
      // A second one would be read past and its entries silently lost.
      if (*el) throw InputError(b.path(), "header", "PLY has two '" + e.name + "' elements");
      *el = &e;
    }
  }
  if (!vertex_el) throw InputError(b.path(), "header", "PLY has no 'vertex' element");
  auto prop_index = [](const PlyElement& e, const char* name) {
    for (std::size_t i = 0; i < e.props.size(); ++i)
      if (e.props[i].name == name && !e.props[i].is_list) return int(i);
    return -1;
  };
  const int ix = prop_index(*vertex_el, "x"), iy = prop_index(*vertex_el, "y"),
            iz = prop_index(*vertex_el, "z");
  if (ix < 0 || iy < 0 || iz < 0)
    throw InputError(b.path(), "header", "PLY vertex element lacks x, y or z");
  const int inx = prop_index(*vertex_el, "nx"), iny = prop_index(*vertex_el, "ny"),
            inz = prop_index(*vertex_el, "nz");
  const bool has_normals = inx >= 0 && iny >= 0 && inz >= 0;
  // The element's vertex index list (vertex_indices, or vertex_index as some writers call it).
  auto index_list = [&](const PlyElement& e) {
    int found = -1;
    for (std::size_t i = 0; i < e.props.size(); ++i) {
      const PlyProperty& p = e.props[i];
      if (!p.is_list || (p.name != "vertex_indices" && p.name != "vertex_index")) continue;
      if (found >= 0)  // the other list's faces would be lost
        throw InputError(b.path(), "header",
                         "PLY " + e.name + " element has both a vertex_indices and a vertex_index list");
      found = int(i);
    }
    if (found < 0)
      throw InputError(b.path(), "header", "PLY " + e.name + " element has no vertex_indices list");
    return found;
  };
  int iidx = -1;
  if (face_el) {
    iidx = index_list(*face_el);
    if (face_el->props[std::size_t(iidx)].type == PlyType::f32 ||
        face_el->props[std::size_t(iidx)].type == PlyType::f64)
      throw InputError(b.path(), "header", "PLY vertex_indices must be an integer type");
  }
  // A strip's list is vertex indices, -1 between strips; each strip is its triangles.
  int istrip = -1;
  if (strip_el) {
    istrip = index_list(*strip_el);
    const PlyType t = strip_el->props[std::size_t(istrip)].type;
    if (t == PlyType::f32 || t == PlyType::f64 || t == PlyType::u8 || t == PlyType::u16 ||
        t == PlyType::u32)
      throw InputError(b.path(), "header",
                       "PLY tristrips vertex_indices must be a signed integer type (-1 ends a strip)");
  }
  b.reserve(vertex_el->count, face_el ? face_el->count : 0);
  out.format = format == "ascii"                  ? "ply-ascii"
               : format == "binary_little_endian" ? "ply-binary-le"
                                                  : "ply-binary-be";

  std::vector<double> row;
  std::vector<Vec3d> vertex_normals;
  std::vector<std::uint32_t> idx;
  std::vector<Vec3d> fn;
  std::size_t nv_file = vertex_el->count;

  // The elements may come in any order. Faces before the vertices (their indices are checked
  // against the vertex count of the header) wait in `pending` until every vertex and normal
  // has been read; faces after the vertices go in at once.
  const bool faces_first = face_el && face_el < vertex_el;
  struct PendingFace {
    std::size_t first, count;
    Place place;
  };
  std::vector<std::uint32_t> pending_corners;
  std::vector<PendingFace> pending;
  auto add_face = [&](const std::uint32_t* corners, std::size_t n, const Place& place) {
    if (has_normals) {
      fn.resize(n);
      for (std::size_t i = 0; i < n; ++i) {
        if (corners[i] >= vertex_normals.size()) b.bad_index(corners[i], place, nv_file);
        fn[i] = vertex_normals[corners[i]];
      }
    }
    b.add_face(corners, n, place, has_normals ? fn.data() : nullptr);
  };
  auto handle_face = [&](const Place& place) {
    if (!faces_first) return add_face(idx.data(), idx.size(), place);
    pending.push_back({pending_corners.size(), idx.size(), place});
    pending_corners.insert(pending_corners.end(), idx.begin(), idx.end());
  };
  auto add_pending_faces = [&] {
    for (const PendingFace& f : pending)
      add_face(pending_corners.data() + f.first, f.count, f.place);
  };
  // Strips wait until every face and vertex is in, then go in as triangles, each strip's
  // winding alternating back (as the VTK reader does with a .vtp's strips).
  struct PendingStrip {
    std::size_t first, count;
    Place place;
  };
  std::vector<std::uint32_t> strip_corners;
  std::vector<PendingStrip> strips;
  std::vector<double> strip_list;  // one instance's list, -1 separators included
  auto handle_strips = [&](const Place& place, auto&& check) {
    std::size_t start = strip_corners.size();
    auto end_strip = [&] {
      if (strip_corners.size() > start) strips.push_back({start, strip_corners.size() - start, place});
      start = strip_corners.size();
    };
    for (double v : strip_list) {
      if (v == -1) {
        end_strip();
        continue;
      }
      strip_corners.push_back(check(v, place));
    }
    end_strip();
  };
  auto add_strips = [&] {
    std::uint32_t tri[3];
    for (std::size_t k = 0; k < strips.size(); ++k) {
      const PendingStrip& st = strips[k];
      const std::uint32_t* ids = strip_corners.data() + st.first;
      for (std::size_t i = 0; i + 2 < st.count; ++i) {
        tri[0] = ids[i];
        tri[1] = ids[i + 1 + (i & 1)];
        tri[2] = ids[i + 2 - (i & 1)];
        add_face(tri, 3, st.place);
      }
      ++b.report().triangle_strips_split;
      b.note("tristrips strip " + std::to_string(k) + ": " +
             std::to_string(st.count >= 2 ? st.count - 2 : 0) + " triangles");
    }
  };
  auto check_index = [&](double v, const Place& place) -> std::uint32_t {
    if (!(v >= 0 && v < double(nv_file))) {  // NaN fails too, before any cast
      if (!(std::abs(v) < 9e18))
        throw InputError(b.path(), place.str(), "face vertex index is not a usable number");
      b.bad_index(static_cast<long long>(v), place, nv_file);
    }
    return static_cast<std::uint32_t>(v);
  };

  if (format == "ascii") {
    // One element instance per line, as every ASCII PLY writer emits.
    for (const PlyElement& e : elements) {
      const bool is_vertex = &e == vertex_el, is_face = &e == face_el, is_strip = &e == strip_el;
      for (std::size_t k = 0; k < e.count; ++k) {
        strip_list.clear();
        do {
          if (!c.next_line())
            c.fail("truncated PLY: file ends after " + std::to_string(k) + " of " +
                   std::to_string(e.count) + " " + e.name + " entries");
        } while (c.at_line_end(false));
        row.clear();
        idx.clear();
        for (std::size_t pi = 0; pi < e.props.size(); ++pi) {
          const PlyProperty& p = e.props[pi];
          if (!p.is_list) {
            row.push_back(c.number(p.name.c_str()));
            continue;
          }
          long long n = c.integer("a list count");
          // Each entry takes two characters at least: a count its line cannot hold is refused
          // before any is read (a strip list of a whole mesh on one line is common).
          if (n < 0 || n > (c.line_end() - c.pos() + 1) / 2)
            c.fail("list count " + std::to_string(n) + " is more than its line holds");
          for (long long i = 0; i < n; ++i) {
            double v = c.number("a list entry");
            if (is_face && int(pi) == iidx) {
              const std::uint32_t i = check_index(v, c.place());
              if (v != double(i)) c.fail("vertex index is not an integer");
              idx.push_back(i);
            } else if (is_strip && int(pi) == istrip) {
              if (v != std::floor(v)) c.fail("vertex index is not an integer");
              strip_list.push_back(v);
            }
          }
          row.push_back(0);
        }
        if (!c.at_line_end(false)) c.fail("extra values after the " + e.name + " entry");
        if (is_vertex) {
          b.add_vertex(row[std::size_t(ix)], row[std::size_t(iy)], row[std::size_t(iz)], c.place());
          if (has_normals)
            vertex_normals.emplace_back(row[std::size_t(inx)], row[std::size_t(iny)],
                                        row[std::size_t(inz)]);
        } else if (is_face) {
          handle_face(c.place());
        } else if (is_strip) {
          handle_strips(c.place(), check_index);
        }
      }
    }
    add_pending_faces();
    add_strips();
    // Lines after the last element are not read: said, as binary STL says its extra bytes.
    std::string from;
    const std::size_t extra = c.count_content_lines_left(false, from);
    if (extra > 0)
      b.note(std::to_string(extra) + " line" + (extra == 1 ? "" : "s") +
             " after the header's elements not read (from " + from + ")");
    return;
  }

  // The body starts after the line end of end_header's line ("\n", "\r\n" or a lone "\r"),
  // as the header's first line ends: after a lone-CR header a body starting with 0x0A would
  // otherwise lose that byte to a CRLF that is not there.
  const std::size_t first_end = bytes.find_first_of("\r\n");
  const bool lone_cr = first_end != std::string::npos && bytes[first_end] == '\r' &&
                       (first_end + 1 == bytes.size() || bytes[first_end + 1] != '\n');
  const char* body = lone_cr && c.line_end() < c.end() && *c.line_end() == '\r' ? c.line_end() + 1 : c.next_line_start();
  PlyBinary in(body, c.end(), format == "binary_big_endian", b.path());
  for (const PlyElement& e : elements) {
    const bool is_vertex = &e == vertex_el, is_face = &e == face_el, is_strip = &e == strip_el;
    const char* what = e.name.c_str();
    // The common face element, a lone list of uchar counts and 32-bit indices, read directly.
    if (is_face && e.props.size() == 1 && e.props[0].count_type == PlyType::u8 &&
        (e.props[0].type == PlyType::i32 || e.props[0].type == PlyType::u32)) {
      for (std::size_t k = 0; k < e.count; ++k) {
        const std::size_t n = std::size_t(in.value(PlyType::u8, what, k));
        idx.resize(n);
        const char* p = in.take(4 * n, what, k);
        for (std::size_t i = 0; i < n; ++i) {
          std::uint32_t u;
          std::memcpy(&u, p + 4 * i, 4);
          if (in.swapped()) u = __builtin_bswap32(u);
          // A negative int32 becomes a huge uint32: out of range either way.
          if (u >= nv_file)
            b.bad_index(e.props[0].type == PlyType::i32 ? std::int32_t(u) : (long long)u,
                        Place{0, k}, nv_file);
          idx[i] = u;
        }
        handle_face(Place{0, k});
      }
      continue;
    }
    for (std::size_t k = 0; k < e.count; ++k) {
      row.clear();
      idx.clear();
      strip_list.clear();
      for (std::size_t pi = 0; pi < e.props.size(); ++pi) {
        const PlyProperty& p = e.props[pi];
        if (!p.is_list) {
          row.push_back(in.value(p.type, what, k));
          continue;
        }
        double n = in.value(p.count_type, what, k);
        if (n < 0)
          throw InputError(b.path(), e.name + " " + std::to_string(k), "negative list count");
        for (std::size_t i = 0; i < std::size_t(n); ++i) {
          double v = in.value(p.type, what, k);
          if (is_face && int(pi) == iidx) idx.push_back(check_index(v, Place{0, k}));
          if (is_strip && int(pi) == istrip) strip_list.push_back(v);
        }
        row.push_back(0);
      }
      if (is_vertex) {
        b.add_vertex(row[std::size_t(ix)], row[std::size_t(iy)], row[std::size_t(iz)],
                     Place{0, k, "vertex"});
        if (has_normals)
          vertex_normals.emplace_back(row[std::size_t(inx)], row[std::size_t(iny)],
                                      row[std::size_t(inz)]);
      } else if (is_face) {
        handle_face(Place{0, k});
      } else if (is_strip) {
        handle_strips(Place{0, k, "tristrips"}, check_index);
      }
    }
  }
  add_pending_faces();
  add_strips();
  if (!in.at_end())
    b.note(std::to_string(in.left()) + (in.left() == 1 ? " byte" : " bytes") +
           " after the header's elements not read");
}

}  // namespace meshlit::detail
