// meshlit's OBJ parser: v, vn and f (with v/vt/vn corners, negative relative indices and
// forward references), mtllib; everything else does not change the surface.

#include <cctype>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "meshio/parsers.hpp"
#include "meshio/text_cursor.hpp"

namespace meshlit::detail {

namespace {
// A backslash ending a line continues it on the next (the OBJ specification's rule, which
// Blender and Assimp follow): at a lone "\\" before the line's end, moves to the next line
// and says whether it has content. Used inside an `f` line, where exporters wrap long
// polygons.
bool continued(TextCursor& c) {
  c.skip_space();
  if (c.here() != '\\') return false;
  const char* after = c.pos() + 1;
  while (after < c.line_end() && (*after == ' ' || *after == '\t')) ++after;
  if (after != c.line_end()) return false;
  if (!c.next_line()) return false;
  return !c.at_line_end();
}
}  // namespace

void read_obj(const std::string& bytes, MeshBuilder& b) {
  TextCursor c(bytes, b.path());
  c.skip_byte_order_mark();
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
      for (;;) {
        while (continued(c)) {
        }
        if (c.at_line_end()) break;
        long long v = resolve(c.integer("a vertex index", true), b.vertex_count(), "vertex");
        long long n = -1;
        if (c.try_char('/')) {
          // Not past a space: in "1/ 2" the corner ends at the slash, and 2 is the next one.
          if (c.here() != '/' && !c.at_token_end()) c.integer("a texture index", true);  // unused
          if (c.try_char('/')) {
            if (c.at_token_end()) c.fail("expected a normal index after '/' in a face corner");
            n = resolve(c.integer("a normal index", true), normals.size(), "normal");
          }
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
    bool with_normals = true, any_normal = false;
    fn.resize(f.count);
    for (std::size_t i = 0; i < f.count; ++i) {
      if (corners[f.first + i] >= b.vertex_count())
        b.bad_index(corners[f.first + i] + 1ll, Place{f.line, 0});
      long long n = corner_normal[f.first + i];
      if (n >= static_cast<long long>(normals.size()))
        throw InputError(b.path(), "line " + std::to_string(f.line),
                         "face refers to normal " + std::to_string(n + 1) + " but the file has " +
                             std::to_string(normals.size()));
      if (n < 0) {
        with_normals = false;
      } else {
        fn[i] = normals[std::size_t(n)];
        any_normal = true;
      }
    }
    if (!with_normals && any_normal) b.some_corners_had_normals();
    b.add_face(&corners[f.first], f.count, Place{f.line, 0}, with_normals ? fn.data() : nullptr);
  }
}

}  // namespace meshlit::detail
