// meshlit's own OBJ, OFF, PLY and STL parsers, and the dispatch by extension.
// Each parser reads the whole file into memory and walks it once with a cursor; numbers go
// through std::from_chars, which rounds correctly (OpenMesh 9.0's readers parse floats).

#include "meshio/read.hpp"

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cstdio>
#include <cstring>
#include <sstream>
#include <unordered_map>

#include <OpenMesh/Core/IO/MeshIO.hh>

#include "meshio/builder.hpp"
#include "meshio/omerr_capture.hpp"

namespace meshlit {

namespace detail {
// In read_vtk.cpp, so that VTK's headers stay out of here.
void read_vtk_polydata(const std::string& path, bool xml, MeshBuilder& b);
// In read_om.cpp.
void read_om(const std::string& path, LoadedMesh& out);
}  // namespace detail

namespace {

constexpr bool kBigEndianHost = __BYTE_ORDER__ == __ORDER_BIG_ENDIAN__;

using detail::MeshBuilder;
using detail::OmerrCapture;
using detail::Place;

// A position in a text file: the current line [p, line_end) and its number.
class TextCursor {
 public:
  TextCursor(const std::string& bytes, const std::string& path)
      : p_(bytes.data()), end_(bytes.data() + bytes.size()), path_(path) {}

  // Moves to the next line; false at the end of the file.
  bool next_line() {
    if (started_) {
      p_ = line_end_;
      if (p_ == end_) return false;
      ++p_;  // the '\n'
    }
    started_ = true;
    if (p_ >= end_) return false;
    ++line_;
    const void* nl = std::memchr(p_, '\n', std::size_t(end_ - p_));
    line_end_ = nl ? static_cast<const char*>(nl) : end_;
    return true;
  }
  std::size_t line() const { return line_; }
  Place place() const { return Place{line_, 0}; }

  void skip_space() {
    while (p_ < line_end_ &&
           (*p_ == ' ' || *p_ == '\t' || *p_ == '\r' || *p_ == '\v' || *p_ == '\f'))
      ++p_;
  }
  // At the end of the line's content (a '#' starts a comment in OBJ and OFF).
  bool at_line_end(bool hash_comments = true) {
    skip_space();
    return p_ == line_end_ || (hash_comments && *p_ == '#');
  }
  std::string_view word() {
    skip_space();
    const char* s = p_;
    while (p_ < line_end_ && !std::isspace(static_cast<unsigned char>(*p_))) ++p_;
    return {s, std::size_t(p_ - s)};
  }
  bool peek(char c) {
    skip_space();
    return p_ < line_end_ && *p_ == c;
  }
  bool try_char(char c) {
    if (p_ < line_end_ && *p_ == c) {
      ++p_;
      return true;
    }
    return false;
  }

  double number(const char* what) {
    skip_space();
    const char* s = p_;
    if (s < line_end_ && *s == '+' && s + 1 < line_end_ && s[1] != '-')
      ++s;  // from_chars
            // takes no '+'
    double v = 0;
    auto [q, ec] = std::from_chars(s, line_end_, v);
    if (ec == std::errc::result_out_of_range) {
      // from_chars reports underflow as out of range too: 1e-400 is read as strtod does (0 or
      // a denormal); only a magnitude past double's largest is an error.
      const std::string text(s, q);
      v = std::strtod(text.c_str(), nullptr);
      if (std::isinf(v)) fail(std::string(what) + " is out of the range of a double");
      ec = std::errc();
    }
    if (ec != std::errc() ||
        (q < line_end_ && !std::isspace(static_cast<unsigned char>(*q)) && *q != '#'))
      fail(std::string("expected ") + what + ", found '" + token_here() + "'");
    p_ = q;
    return v;
  }
  // An integer; unless `followed_by_slash_ok` (OBJ corners), the whole token must be one.
  long long integer(const char* what, bool followed_by_slash_ok = false) {
    skip_space();
    const char* s = p_;
    if (s < line_end_ && *s == '+' && s + 1 < line_end_ && s[1] != '-') ++s;
    long long v = 0;
    auto [q, ec] = std::from_chars(s, line_end_, v);
    const bool ends = q == line_end_ || std::isspace(static_cast<unsigned char>(*q)) || *q == '#' ||
                      (followed_by_slash_ok && *q == '/');
    if (ec != std::errc() || !ends)
      fail(std::string("expected ") + what + ", found '" + token_here() + "'");
    p_ = q;
    return v;
  }
  // True when the next character ends a token.
  bool at_token_end() const {
    return p_ == line_end_ || std::isspace(static_cast<unsigned char>(*p_));
  }

  [[noreturn]] void fail(const std::string& cause) const {
    throw InputError(path_, place_str(), cause);
  }
  // "line N", or "" before the first line (an empty file is at fault as a whole).
  std::string place_str() const { return line_ ? "line " + std::to_string(line_) : std::string(); }
  std::string token_here() const {
    const char* s = p_;
    while (s < line_end_ && (*s == ' ' || *s == '\t')) ++s;
    const char* e = s;
    while (e < line_end_ && !std::isspace(static_cast<unsigned char>(*e)) && e - s < 40) ++e;
    return s == e ? std::string("end of line") : std::string(s, e);
  }
  const char* pos() const { return p_; }
  const char* line_end() const { return line_end_; }
  const char* end() const { return end_; }

 private:
  const char* p_;
  const char* end_;
  const char* line_end_ = nullptr;
  std::size_t line_ = 0;
  bool started_ = false;
  const std::string& path_;
};

// ---------------------------------------------------------------- OBJ

void read_obj(const std::string& bytes, MeshBuilder& b) {
  TextCursor c(bytes, b.path());
  struct PendingFace {
    std::size_t first, count, line;
  };
  std::vector<Vec3d> normals;
  std::vector<std::uint32_t> corners;    // vertex index per corner
  std::vector<long long> corner_normal;  // normal index per corner, -1 if none
  std::vector<PendingFace> faces;
  const std::size_t guess = bytes.size() / 40;
  corners.reserve(guess);
  faces.reserve(guess / 2);

  // 1-based; negative counts back from the last one defined so far. A positive index may
  // name a vertex defined further on: ranges are checked once the whole file is read.
  auto resolve = [&](long long i, std::size_t count, const char* what) -> long long {
    const long long r = i > 0 ? i - 1 : static_cast<long long>(count) + i;
    if (i == 0 || r < 0)
      c.fail(std::string("face refers to ") + what + " " + std::to_string(i) + " but " +
             std::to_string(count) + " are defined before it");
    return r;
  };

  while (c.next_line()) {
    if (c.at_line_end()) continue;
    std::string_view kw = c.word();
    if (kw == "v") {
      double x = c.number("x coordinate"), y = c.number("y coordinate"),
             z = c.number("z coordinate");
      b.add_vertex(x, y, z, c.place());
    } else if (kw == "vn") {
      double x = c.number("normal x"), y = c.number("normal y"), z = c.number("normal z");
      normals.emplace_back(x, y, z);
    } else if (kw == "f") {
      PendingFace f{corners.size(), 0, c.line()};
      while (!c.at_line_end()) {
        long long v = resolve(c.integer("a vertex index", true), b.vertex_count(), "vertex");
        long long n = -1;
        if (c.try_char('/')) {
          if (!c.peek('/') && !c.at_token_end()) c.integer("a texture index", true);  // unused
          if (c.try_char('/'))
            n = resolve(c.integer("a normal index", true), normals.size(), "normal");
        }
        if (!c.at_token_end()) c.fail("malformed face corner '" + c.token_here() + "'");
        if (v >= 0xffffffffll) b.bad_index(v + 1, c.place());
        corners.push_back(static_cast<std::uint32_t>(v));
        corner_normal.push_back(n);
        ++f.count;
      }
      if (f.count == 0) c.fail("face with no vertices");
      faces.push_back(f);
    } else if (kw == "mtllib") {
      c.skip_space();
      if (b.loaded().material_library.empty()) {
        std::string_view rest(c.pos(), std::size_t(c.line_end() - c.pos()));
        while (!rest.empty() && std::isspace(static_cast<unsigned char>(rest.back())))
          rest.remove_suffix(1);
        b.loaded().material_library = std::string(rest);
      }
    }
    // Everything else (vt, g, o, s, usemtl, l, p, ...) does not change the surface.
  }

  b.reserve(b.vertex_count(), faces.size());
  b.set_index_base(1);  // OBJ users count vertices from 1
  std::vector<Vec3d> fn;
  for (const PendingFace& f : faces) {
    bool with_normals = true;
    fn.resize(f.count);
    for (std::size_t i = 0; i < f.count; ++i) {
      if (corners[f.first + i] >= b.vertex_count())
        b.bad_index(corners[f.first + i] + 1ll, Place{f.line, 0});
      long long n = corner_normal[f.first + i];
      if (n >= static_cast<long long>(normals.size()))
        throw InputError(b.path(), "line " + std::to_string(f.line),
                         "face refers to normal " + std::to_string(n + 1) + " but the file has " +
                             std::to_string(normals.size()));
      if (n < 0)
        with_normals = false;
      else
        fn[i] = normals[std::size_t(n)];
    }
    b.add_face(&corners[f.first], f.count, Place{f.line, 0}, with_normals ? fn.data() : nullptr);
  }
}

// ---------------------------------------------------------------- OFF

void read_off(const std::string& bytes, MeshBuilder& b) {
  TextCursor c(bytes, b.path());
  auto next_content_line = [&](const char* expecting) {
    do {
      if (!c.next_line())
        throw InputError(b.path(), c.place_str(),
                         std::string("file ends where ") + expecting + " was expected");
    } while (c.at_line_end());
  };
  next_content_line("the OFF header");
  std::string_view head = c.word();
  const bool has_normals = head.find('N') != std::string_view::npos;
  if (head.size() < 3 || head.substr(head.size() - 3) != "OFF" ||
      head.find_first_of("4n") != std::string_view::npos)
    c.fail("not an OFF header: '" + std::string(head) + "' (expected OFF, COFF, NOFF, CNOFF)");
  if (c.peek('B')) {
    if (c.word() == "BINARY") c.fail("binary OFF is not supported");
    c.fail("unexpected word after the OFF keyword");
  }
  // The counts may follow the keyword on its line ("OFF 8 6 12") or have a line of their own.
  if (c.at_line_end()) next_content_line("the vertex and face counts");
  long long nv = c.integer("the vertex count"), nf = c.integer("the face count");
  if (nv < 0 || nf < 0) c.fail("negative vertex or face count");
  const std::size_t max_count = bytes.size();  // every entry takes at least a byte
  if (std::size_t(nv) > max_count || std::size_t(nf) > max_count)
    c.fail("counts " + std::to_string(nv) + " and " + std::to_string(nf) +
           " cannot fit in a file of " + std::to_string(bytes.size()) + " bytes");
  b.reserve(std::size_t(nv), std::size_t(nf));
  std::vector<Vec3d> vertex_normals;
  for (long long i = 0; i < nv; ++i) {
    next_content_line("a vertex");
    double x = c.number("x coordinate"), y = c.number("y coordinate"), z = c.number("z coordinate");
    b.add_vertex(x, y, z, c.place());
    if (has_normals) {
      double a = c.number("normal x"), n2 = c.number("normal y"), n3 = c.number("normal z");
      vertex_normals.emplace_back(a, n2, n3);
    }
  }
  std::vector<std::uint32_t> idx;
  std::vector<Vec3d> fn;
  for (long long f = 0; f < nf; ++f) {
    next_content_line("a face");
    long long n = c.integer("the face's vertex count");
    if (n < 1 || n > nv) c.fail("face vertex count " + std::to_string(n) + " is out of range");
    idx.resize(std::size_t(n));
    for (long long i = 0; i < n; ++i) {
      long long v = c.integer("a vertex index");
      if (v < 0 || v >= nv) b.bad_index(v, c.place());
      idx[std::size_t(i)] = static_cast<std::uint32_t>(v);
    }
    // Anything after the indices is a face colour, which does not change the surface.
    if (has_normals) {
      fn.resize(idx.size());
      for (std::size_t i = 0; i < idx.size(); ++i) fn[i] = vertex_normals[idx[i]];
    }
    b.add_face(idx.data(), idx.size(), c.place(), has_normals ? fn.data() : nullptr);
  }
}

// ---------------------------------------------------------------- STL

// STL lists each triangle's corners; corners with bit-identical coordinates are one vertex.
class Welder {
 public:
  explicit Welder(MeshBuilder& b) : b_(b) {}
  std::uint32_t vertex(double x, double y, double z, const Place& place) {
    Key k{x + 0.0, y + 0.0, z + 0.0};  // +0.0 folds -0 into 0
    auto [it, inserted] = map_.try_emplace(k, static_cast<std::uint32_t>(b_.vertex_count()));
    if (inserted) b_.add_vertex(x, y, z, place);
    return it->second;
  }
  void reserve(std::size_t n) { map_.reserve(n); }

 private:
  struct Key {
    double x, y, z;
    bool operator==(const Key& o) const { return x == o.x && y == o.y && z == o.z; }
  };
  struct Hash {
    std::size_t operator()(const Key& k) const {
      std::uint64_t h = 1469598103934665603ull;
      for (double d : {k.x, k.y, k.z}) {
        std::uint64_t u;
        std::memcpy(&u, &d, 8);
        h = (h ^ u) * 1099511628211ull;
        h ^= h >> 29;
      }
      return std::size_t(h);
    }
  };
  MeshBuilder& b_;
  std::unordered_map<Key, std::uint32_t, Hash> map_;
};

float read_le_float(const char* p) {
  std::uint32_t u;
  std::memcpy(&u, p, 4);
  if constexpr (kBigEndianHost) u = __builtin_bswap32(u);
  float f;
  std::memcpy(&f, &u, 4);
  return f;
}

void read_stl(const std::string& bytes, MeshBuilder& b) {
  const std::size_t size = bytes.size();
  std::uint32_t count = 0;
  if (size >= 84) {
    std::memcpy(&count, bytes.data() + 80, 4);
    if constexpr (kBigEndianHost) count = __builtin_bswap32(count);
  }
  const bool looks_ascii = size >= 5 && bytes.compare(0, 5, "solid") == 0;
  if (size >= 84 && 84 + 50ull * count == size) {  // binary, whatever its header says
    Welder w(b);
    w.reserve(count / 2 + 3);
    b.reserve(count / 2 + 3, count);
    for (std::uint32_t t = 0; t < count; ++t) {
      const char* rec = bytes.data() + 84 + 50ull * t + 12;  // skip the facet normal
      std::uint32_t v[3];
      for (int k = 0; k < 3; ++k)
        v[k] = w.vertex(read_le_float(rec + 12 * k), read_le_float(rec + 12 * k + 4),
                        read_le_float(rec + 12 * k + 8), Place{0, t});
      b.add_face(v, 3, Place{0, t});
    }
    return;
  }
  if (!looks_ascii) {
    if (size < 84)
      throw InputError(
          b.path(), "",
          "truncated STL: " + std::to_string(size) + " bytes, shorter than a binary STL header");
    throw InputError(b.path(), "header",
                     "binary STL declares " + std::to_string(count) + " triangles (" +
                         std::to_string(84 + 50ull * count) + " bytes) but the file has " +
                         std::to_string(size) + " bytes");
  }
  TextCursor c(bytes, b.path());
  Welder w(b);
  std::uint32_t v[3];
  int in_loop = -1;  // corners seen in the current loop, -1 outside a loop
  bool in_solid = false, ended = false;
  std::size_t loop_line = 0;
  while (c.next_line()) {
    if (c.at_line_end(false)) continue;
    std::string_view kw = c.word();
    if (kw == "solid") {
      in_solid = true;
    } else if (kw == "endsolid") {
      ended = true;
      in_solid = false;
    } else if (kw == "facet" || kw == "endfacet") {
      if (!in_solid) c.fail("'" + std::string(kw) + "' outside 'solid'");
    } else if (kw == "outer") {
      if (in_loop >= 0) c.fail("'outer loop' inside a loop");
      in_loop = 0;
      loop_line = c.line();
    } else if (kw == "vertex") {
      if (in_loop < 0) c.fail("'vertex' outside 'outer loop'");
      double x = c.number("x coordinate"), y = c.number("y coordinate"),
             z = c.number("z coordinate");
      if (in_loop >= 3) c.fail("a facet with more than 3 vertices");
      v[in_loop++] = w.vertex(x, y, z, c.place());
    } else if (kw == "endloop") {
      if (in_loop != 3)
        c.fail("a facet with " + std::to_string(std::max(in_loop, 0)) + " vertices, expected 3");
      b.add_face(v, 3, Place{loop_line, 0});
      in_loop = -1;
    } else {
      c.fail("unexpected '" + std::string(kw) + "' in ASCII STL");
    }
  }
  if (in_loop >= 0 || in_solid || !ended)
    throw InputError(b.path(), c.place_str(), "truncated ASCII STL: file ends before 'endsolid'");
}

// ---------------------------------------------------------------- PLY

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
  for (const PlyElement& e : elements) {
    if (e.name == "vertex") vertex_el = &e;
    if (e.name == "face") face_el = &e;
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
  int iidx = -1;
  if (face_el) {
    for (std::size_t i = 0; i < face_el->props.size(); ++i) {
      const PlyProperty& p = face_el->props[i];
      if (p.is_list && (p.name == "vertex_indices" || p.name == "vertex_index")) iidx = int(i);
    }
    if (iidx < 0)
      throw InputError(b.path(), "header", "PLY face element has no vertex_indices list");
    if (face_el->props[std::size_t(iidx)].type == PlyType::f32 ||
        face_el->props[std::size_t(iidx)].type == PlyType::f64)
      throw InputError(b.path(), "header", "PLY vertex_indices must be an integer type");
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

  auto handle_face = [&](std::size_t fi, const Place& place) {
    if (has_normals) {
      fn.resize(idx.size());
      for (std::size_t i = 0; i < idx.size(); ++i) fn[i] = vertex_normals[idx[i]];
    }
    (void)fi;
    b.add_face(idx.data(), idx.size(), place, has_normals ? fn.data() : nullptr);
  };
  auto check_index = [&](double v, const Place& place) -> std::uint32_t {
    if (!(v >= 0 && v < double(nv_file))) {  // NaN fails too, before any cast
      if (!(std::abs(v) < 9e18))
        throw InputError(b.path(), place.str(), "face vertex index is not a usable number");
      b.bad_index(static_cast<long long>(v), place);
    }
    return static_cast<std::uint32_t>(v);
  };

  if (format == "ascii") {
    // One element instance per line, as every ASCII PLY writer emits.
    for (const PlyElement& e : elements) {
      const bool is_vertex = &e == vertex_el, is_face = &e == face_el;
      for (std::size_t k = 0; k < e.count; ++k) {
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
          if (n < 0 || n > 1'000'000) c.fail("list count " + std::to_string(n) + " is invalid");
          for (long long i = 0; i < n; ++i) {
            double v = c.number("a list entry");
            if (is_face && int(pi) == iidx) {
              const std::uint32_t i = check_index(v, c.place());
              if (v != double(i)) c.fail("vertex index is not an integer");
              idx.push_back(i);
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
          handle_face(k, c.place());
        }
      }
    }
    return;
  }

  const char* body = c.pos();
  // The header's last line ends at the '\n' after end_header.
  while (body < c.end() && *body != '\n') ++body;
  if (body < c.end()) ++body;
  PlyBinary in(body, c.end(), format == "binary_big_endian", b.path());
  for (const PlyElement& e : elements) {
    const bool is_vertex = &e == vertex_el, is_face = &e == face_el;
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
                        Place{0, k});
          idx[i] = u;
        }
        handle_face(k, Place{0, k});
      }
      continue;
    }
    for (std::size_t k = 0; k < e.count; ++k) {
      row.clear();
      idx.clear();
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
        handle_face(k, Place{0, k});
      }
    }
  }
}

}  // namespace

std::string lowercase_extension(const std::string& path) {
  const std::size_t slash = path.find_last_of('/');
  const std::size_t dot = path.find_last_of('.');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return {};
  std::string ext = path.substr(dot + 1);
  for (char& ch : ext) ch = char(std::tolower(static_cast<unsigned char>(ch)));
  return ext;
}

const char* mesh_extensions() {
  return ".obj .off .ply .stl .om .vtp .vtk";
}

std::string read_file_bytes(const std::string& path) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) throw InputError(path, "", std::string("cannot open: ") + std::strerror(errno));
  std::string bytes;
  char buf[1 << 16];
  std::size_t n;
  if (std::fseek(f, 0, SEEK_END) == 0) {
    long size = std::ftell(f);
    if (size > 0) bytes.reserve(std::size_t(size));
    std::rewind(f);
  }
  while ((n = std::fread(buf, 1, sizeof buf, f)) > 0) bytes.append(buf, n);
  const bool failed = std::ferror(f);
  const int err = errno;
  std::fclose(f);
  if (failed) throw InputError(path, "", std::string("cannot read: ") + std::strerror(err));
  return bytes;
}

LoadedMesh mesh_from_polygons(const std::vector<std::array<double, 3>>& points,
                              const std::vector<std::vector<int>>& faces, const std::string& name) {
  LoadedMesh out;
  out.format = "generated";
  MeshBuilder b(out, name);
  OmerrCapture quiet;
  b.reserve(points.size(), faces.size());
  for (std::size_t i = 0; i < points.size(); ++i)
    b.add_vertex(points[i][0], points[i][1], points[i][2], Place{0, i, "vertex"});
  std::vector<std::uint32_t> idx;
  for (std::size_t f = 0; f < faces.size(); ++f) {
    idx.clear();
    for (int i : faces[f]) {
      if (i < 0 || std::size_t(i) >= points.size()) b.bad_index(i, Place{0, f});
      idx.push_back(std::uint32_t(i));
    }
    b.add_face(idx.data(), idx.size(), Place{0, f});
  }
  b.finish();
  return out;
}

LoadedMesh read_mesh_file(const std::string& path) {
  const std::string ext = lowercase_extension(path);
  LoadedMesh out;
  out.path = path;
  if (ext == "om") {
    out.format = "om";
    detail::read_om(path, out);
    return out;
  }
  const bool ours = ext == "obj" || ext == "off" || ext == "ply" || ext == "stl";
  if (!ours && ext != "vtp" && ext != "vtk")
    throw InputError(
        path, "",
        (ext.empty() ? std::string("no file extension") : "unknown mesh format '." + ext + "'") +
            " (expected one of " + mesh_extensions() + ")");
  if (ours) return read_mesh_bytes(read_file_bytes(path), ext, path);
  MeshBuilder b(out, path);
  OmerrCapture quiet;  // OpenMesh prints a line for every face it refuses; the report says it
  out.format = ext;
  detail::read_vtk_polydata(path, ext == "vtp", b);
  b.finish();
  return out;
}

LoadedMesh read_mesh_bytes(const std::string& bytes, const std::string& format,
                           const std::string& name) {
  LoadedMesh out;
  out.path = name;
  out.format = format;
  MeshBuilder b(out, name);
  OmerrCapture quiet;
  if (format == "obj")
    read_obj(bytes, b);
  else if (format == "off")
    read_off(bytes, b);
  else if (format == "stl")
    read_stl(bytes, b);
  else if (format == "ply")
    read_ply(bytes, b, out);
  else
    throw InputError(name, "", "read_mesh_bytes reads obj, off, ply, stl; not '" + format + "'");
  b.finish();
  return out;
}

}  // namespace meshlit
