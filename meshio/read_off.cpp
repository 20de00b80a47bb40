// meshlit's OFF parser: OFF, COFF, NOFF, CNOFF (ASCII), the counts on the keyword's line or
// their own.

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "meshio/parsers.hpp"
#include "meshio/text_cursor.hpp"

namespace meshlit::detail {

void read_off(const std::string& bytes, MeshBuilder& b) {
  TextCursor c(bytes, b.path());
  c.skip_byte_order_mark();
  auto next_content_line = [&](const char* expecting) {
    do {
      if (!c.next_line())
        throw InputError(b.path(), c.place_str(),
                         std::string("file ends where ") + expecting + " was expected");
    } while (c.at_line_end());
  };
  next_content_line("the OFF header");
  // [ST][C][N]OFF (Geomview's prefixes in their order; 4 and n, other dimensions, are not
  // read). A vertex line is x y z, then the normal with N; colours and texture coordinates
  // after that do not change the surface.
  std::string_view head = c.word();
  std::string_view rest = head;
  for (std::string_view prefix : {"ST", "C", "N"})
    if (rest.substr(0, prefix.size()) == prefix) rest.remove_prefix(prefix.size());
  const bool has_normals = head.size() >= 4 && head.substr(head.size() - 4) == "NOFF";
  if (rest != "OFF")
    c.fail("not an OFF header: '" + std::string(head) +
           "' (expected OFF, with the prefixes ST, C, N in that order: COFF, NOFF, CNOFF, STOFF, ...)");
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
    // A count above the vertex count must repeat a vertex: the face rules (read.hpp) drop or
    // repair it, as in every other format. The indices are stored as they are read, so a
    // count the line cannot hold fails at its end, having taken no more than the line.
    long long n = c.integer("the face's vertex count");
    if (n < 0) c.fail("face vertex count " + std::to_string(n) + " is negative");
    idx.clear();
    for (long long i = 0; i < n; ++i) {
      long long v = c.integer("a vertex index");
      if (v < 0 || v >= nv) b.bad_index(v, c.place());
      idx.push_back(static_cast<std::uint32_t>(v));
    }
    // Anything after the indices is a face colour, which does not change the surface.
    if (has_normals) {
      fn.resize(idx.size());
      for (std::size_t i = 0; i < idx.size(); ++i) fn[i] = vertex_normals[idx[i]];
    }
    b.add_face(idx.data(), idx.size(), c.place(), has_normals ? fn.data() : nullptr);
  }
  // Lines after the declared faces are not read: said, as binary STL says its extra bytes.
  std::string from;
  const std::size_t extra = c.count_content_lines_left(true, from);
  if (extra > 0)
    b.note(std::to_string(extra) + " line" + (extra == 1 ? "" : "s") + " after the " +
           std::to_string(nf) + (nf == 1 ? " declared face" : " declared faces") + " not read (from " +
           from + ")");
}

}  // namespace meshlit::detail
