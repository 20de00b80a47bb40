// meshlit's STL parser: binary (whenever the size matches its triangle count, whatever the
// header says) and ASCII; corners with bit-identical coordinates are welded into one vertex.

#include <algorithm>
#include <cctype>
#include <cstdint>
#include <cstring>
#include <cstdlib>
#include <string>
#include <string_view>
#include <unordered_map>

#include "meshio/parsers.hpp"
#include "meshio/text_cursor.hpp"

namespace meshlit::detail {
namespace {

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

std::string lowercase(std::string s) {
  for (char& ch : s) ch = char(std::tolower(static_cast<unsigned char>(ch)));
  return s;
}

float read_le_float(const char* p) {
  std::uint32_t u;
  std::memcpy(&u, p, 4);
  if constexpr (kBigEndianHost) u = __builtin_bswap32(u);
  float f;
  std::memcpy(&f, &u, 4);
  return f;
}
}  // namespace

void read_stl(const std::string& bytes, MeshBuilder& b) {
  const std::size_t size = bytes.size();
  std::uint32_t count = 0;
  if (size >= 84) {
    std::memcpy(&count, bytes.data() + 80, 4);
    if constexpr (kBigEndianHost) count = __builtin_bswap32(count);
  }
  // ASCII STL starts with "solid", in any case, after white space or a byte order mark.
  std::size_t first = bytes.compare(0, 3, "\xEF\xBB\xBF") == 0 ? 3 : 0;
  while (first < size && std::isspace(static_cast<unsigned char>(bytes[first]))) ++first;
  const bool looks_ascii = size >= first + 5 && lowercase(bytes.substr(first, 5)) == "solid";
  // "solid" starts the header of some binary STL files too ("SolidWorks ..."): it is ASCII only
  // if the line after it starts a facet (or ends the solid).
  bool ascii_body = looks_ascii && size < 84;
  if (looks_ascii && size >= 84) {
    TextCursor peek(bytes, b.path());
    peek.skip_byte_order_mark();
    while (peek.next_line() && peek.at_line_end(false)) {  // to the "solid" line
    }
    while (peek.next_line() && peek.at_line_end(false)) {  // to the one after it
    }
    const std::string next = lowercase(std::string(peek.word()));
    ascii_body = next == "facet" || next == "endsolid";
  }
  // Binary whenever the size fits the count, whatever its header says; a binary file with
  // bytes after its last triangle (some exporters pad) is read too, and the report says so.
  const bool binary = size >= 84 && (84 + 50ull * count == size ||
                                     (!ascii_body && count > 0 && 84 + 50ull * count < size));
  if (binary) {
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
    if (const std::uint64_t extra = size - (84 + 50ull * count))
      b.note(std::to_string(extra) + " bytes after the last of the " + std::to_string(count) +
             " triangles the header declares: ignored");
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
  if (!ascii_body) {
    // No ASCII STL, and its size says no binary STL.
    throw InputError(b.path(), "header",
                     "neither ASCII STL (no 'facet' after 'solid ...') nor binary STL (84 + 50 x " +
                         std::to_string(count) + " = " + std::to_string(84 + 50ull * count) +
                         " bytes for its count of " + std::to_string(count) +
                         " triangles; the file has " + std::to_string(size) + " bytes)");
  }
  TextCursor c(bytes, b.path());
  c.skip_byte_order_mark();
  Welder w(b);
  std::uint32_t v[3];
  int in_loop = -1;  // corners seen in the current loop, -1 outside a loop
  bool in_solid = false, ended = false;
  std::size_t loop_line = 0, facet_line = 0;
  // ASCII STL is a stream of words, whatever the lines: a facet may be written on one line,
  // a vertex's numbers on several. Messages still name the line a word is on.
  c.next_line();
  auto at_end = [&] {
    while (c.at_line_end(false))
      if (!c.next_line()) return true;
    return false;
  };
  auto truncated = [&] {
    throw InputError(b.path(), c.place_str(), "truncated ASCII STL: file ends before 'endsolid'");
  };
  auto number = [&](const char* what) {
    if (at_end()) truncated();
    return c.number(what);
  };
  auto keyword_after = [&](const char* first, const char* second) {
    const std::string next = at_end() ? std::string() : std::string(c.word());
    if (lowercase(next) != second)
      c.fail(std::string("expected '") + second + "' after '" + first + "', found '" +
             (next.empty() ? std::string("end of file") : next) + "'");
  };
  auto rest_of_line = [&] {  // a solid's name
    while (!c.at_line_end(false)) c.word();
  };
  const char* numbers_of = nullptr;  // the keyword whose numbers were just read
  while (!at_end()) {
    // Keywords in any case: some exporters write "SOLID", "FACET NORMAL".
    const std::string_view word = c.word();
    const std::string kw = lowercase(std::string(word));
    const char* after = numbers_of;
    numbers_of = nullptr;
    if (kw == "solid") {
      in_solid = true;
      rest_of_line();
    } else if (kw == "endsolid") {
      ended = true;
      in_solid = false;
      rest_of_line();
    } else if (kw == "facet") {
      if (!in_solid) c.fail("'" + std::string(word) + "' outside 'solid'");
      facet_line = c.line();
      keyword_after("facet", "normal");
      // The facet normal is ignored (normals come from the faces), so only its form is
      // checked: a number, if beyond double's range (1e400), as the file loaded before.
      for (const char* what : {"normal x", "normal y", "normal z"}) {
        if (at_end()) truncated();
        const std::string w(c.word());
        char* end = nullptr;
        (void)std::strtod(w.c_str(), &end);
        if (w.empty() || end != w.c_str() + w.size())
          c.fail(std::string("expected ") + what + ", found '" + w + "'");
      }
      numbers_of = "facet normal";
    } else if (kw == "endfacet") {
      if (!in_solid) c.fail("'" + std::string(word) + "' outside 'solid'");
      facet_line = 0;
    } else if (kw == "outer") {
      if (in_loop >= 0) c.fail("'outer loop' inside a loop");
      in_loop = 0;
      loop_line = c.line();
      keyword_after("outer", "loop");
    } else if (kw == "vertex") {
      if (in_loop < 0) c.fail("'vertex' outside 'outer loop'");
      const Place place = c.place();
      const double x = number("x coordinate"), y = number("y coordinate"), z = number("z coordinate");
      if (in_loop >= 3) c.fail("a facet with more than 3 vertices");
      v[in_loop++] = w.vertex(x, y, z, place);
      numbers_of = "vertex";
    } else if (kw == "endloop") {
      if (in_loop != 3)
        c.fail("a facet with " + std::to_string(std::max(in_loop, 0)) + " vertices, expected 3");
      // The face is where its facet starts (a loop without one, where the loop does).
      b.add_face(v, 3, Place{facet_line ? facet_line : loop_line, 0});
      in_loop = -1;
    } else if (after && !word.empty() &&
               (std::isdigit(static_cast<unsigned char>(word[0])) || word[0] == '-' ||
                word[0] == '+' || word[0] == '.')) {
      c.fail(std::string("'") + after + "' with a fourth number '" + std::string(word) + "' (" +
             (after[0] == 'v' ? "a vertex has x y z" : "a normal has x y z") + ")");
    } else {
      c.fail("unexpected '" + std::string(word) + "' in ASCII STL");
    }
  }
  if (in_loop >= 0 || in_solid || !ended) truncated();
}

}  // namespace meshlit::detail
