// LoadedMesh::face_line and vertex_line (meshio/mesh.hpp), and file_place (meshio/info.hpp),
// which the app's pixel probe shows: for every text format, each face and vertex is on the
// line the test finds for it in the file's own text (split into lines and read here, not by
// meshlit's parsers), with comments, blank lines, LF, CRLF and CR line ends, and faces the
// loader dropped, fixed or kept with copies of their vertices. Formats without lines have none,
// and say why.

#include <array>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <iterator>
#include <map>
#include <ostream>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include <gtest/gtest.h>

#include "meshio/info.hpp"
#include "meshio/mesh.hpp"
#include "meshio/orient.hpp"
#include "meshio/read.hpp"

#ifndef MESHLIT_TEST_DATA
#error "MESHLIT_TEST_DATA (a string literal: the absolute path of tests/data) must be defined"
#endif

namespace {

using meshlit::FilePlace;
using meshlit::LoadedMesh;
using meshlit::Mesh;
using Lines = std::vector<std::uint32_t>;

std::string data(const std::string& name) {
  return std::string(MESHLIT_TEST_DATA) + "/" + name;
}

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// The lines as an editor numbers them (from 1): each ended by "\n", "\r\n" or a lone "\r".
std::vector<std::string> text_lines(const std::string& s) {
  std::vector<std::string> out;
  std::string line;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s[i] == '\n' || s[i] == '\r') {
      out.push_back(line);
      line.clear();
      if (s[i] == '\r' && i + 1 < s.size() && s[i + 1] == '\n') ++i;
    } else {
      line += s[i];
    }
  }
  if (!line.empty()) out.push_back(line);
  return out;
}

std::vector<std::string> words(std::string line, bool hash_comments) {
  if (hash_comments) line = line.substr(0, line.find('#'));
  std::istringstream in(line);
  return {std::istream_iterator<std::string>(in), std::istream_iterator<std::string>()};
}

struct Expected {
  Lines face, vertex;  // by file face, by file vertex
};

// OBJ: every `f` line is a face, every `v` line a vertex.
Expected predict_obj(const std::vector<std::string>& lines) {
  Expected e;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const auto w = words(lines[i], true);
    if (!w.empty() && w[0] == "v") e.vertex.push_back(std::uint32_t(i + 1));
    if (!w.empty() && w[0] == "f") e.face.push_back(std::uint32_t(i + 1));
  }
  return e;
}

// OFF: the lines with content after comments: the keyword (perhaps with the counts), the
// counts, then a line per vertex and a line per face.
Expected predict_off(const std::vector<std::string>& lines) {
  std::vector<std::pair<std::uint32_t, std::vector<std::string>>> content;
  for (std::size_t i = 0; i < lines.size(); ++i)
    if (auto w = words(lines[i], true); !w.empty()) content.push_back({std::uint32_t(i + 1), w});
  std::size_t k = 0;
  std::vector<std::string> counts = content.at(k++).second;
  counts.erase(counts.begin());  // the keyword
  if (counts.empty()) counts = content.at(k++).second;
  const std::size_t nv = std::stoul(counts.at(0)), nf = std::stoul(counts.at(1));
  Expected e;
  for (std::size_t i = 0; i < nv; ++i) e.vertex.push_back(content.at(k++).first);
  for (std::size_t i = 0; i < nf; ++i) e.face.push_back(content.at(k++).first);
  return e;
}

// ASCII PLY: the header's elements in order, then a line per entry (blank lines skipped).
Expected predict_ply(const std::vector<std::string>& lines) {
  std::vector<std::pair<std::string, std::size_t>> elements;
  std::size_t i = 0;
  for (; i < lines.size(); ++i) {
    const auto w = words(lines[i], false);
    if (!w.empty() && w[0] == "element") elements.push_back({w.at(1), std::stoul(w.at(2))});
    if (!w.empty() && w[0] == "end_header") break;
  }
  ++i;
  Expected e;
  for (const auto& [name, count] : elements)
    for (std::size_t n = 0; n < count; ++n, ++i) {
      while (words(lines.at(i), false).empty()) ++i;
      if (name == "vertex") e.vertex.push_back(std::uint32_t(i + 1));
      if (name == "face") e.face.push_back(std::uint32_t(i + 1));
    }
  return e;
}

// ASCII STL: a face per `facet`; a vertex per place its corners name (bit-identical
// coordinates are one vertex), at the first `vertex` line naming it.
Expected predict_stl(const std::vector<std::string>& lines) {
  Expected e;
  std::map<std::array<double, 3>, std::size_t> seen;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const auto w = words(lines[i], false);
    if (!w.empty() && w[0] == "facet") e.face.push_back(std::uint32_t(i + 1));
    if (!w.empty() && w[0] == "vertex") {
      const std::array<double, 3> p{std::stod(w.at(1)) + 0.0, std::stod(w.at(2)) + 0.0,
                                    std::stod(w.at(3)) + 0.0};
      if (seen.emplace(p, seen.size()).second) e.vertex.push_back(std::uint32_t(i + 1));
    }
  }
  return e;
}

Expected predict(const std::string& format, const std::string& bytes) {
  const auto lines = text_lines(bytes);
  if (format == "obj") return predict_obj(lines);
  if (format == "off") return predict_off(lines);
  if (format == "ply") return predict_ply(lines);
  return predict_stl(lines);
}

// ---------------------------------------------------------------- files written here

// Comments, blank lines and indentation, a face dropped before the kept ones, a face with a
// repeated vertex (fixed), and in OFF a face kept with copies of its vertices.
const char* const kObj =
    "# a corner of a grid, with what people leave in files\n"
    "\n"
    "mtllib none.mtl\n"
    "v 0 0 0\n"
    "   # an indented comment\n"
    "v 1 0 0\n"
    "\n"
    "v 1 1 0\n"
    "\tv 0 1 0\n"
    "vn 0 0 1\n"
    "f 1 2 2        # dropped: two distinct vertices\n"
    "g quad\n"
    "f 1 2 3 4\n"
    "v 2 0 0\n"
    "f 2 5 3 3      # the repeat removed, kept\n";
const char* const kOff =
    "# a comment before the keyword\n"
    "OFF\n"
    "# the counts next\n"
    "4 3 0\n"
    "\n"
    "0 0 0\n"
    "1 0 0  # after a vertex\n"
    "1 1 0\n"
    "0 1 0\n"
    "3 0 1 1\n"
    "4 0 1 2 3\n"
    "\n"
    "3 0 2 3\n";  // the quad's edges 2-3 and 3-0 again, the same way: kept with copies
const char* const kPly =
    "ply\n"
    "format ascii 1.0\n"
    "comment made by hand\n"
    "element vertex 4\n"
    "property float x\n"
    "property float y\n"
    "property float z\n"
    "element face 3\n"
    "property list uchar int vertex_indices\n"
    "end_header\n"
    "0 0 0\n"
    "\n"
    "1 0 0\n"
    "1 1 0\n"
    "0 1 0\n"
    "3 0 0 1\n"
    "4 0 1 2 3\n"
    "3 1 1 1\n";
const char* const kStl =
    "solid two\n"
    "\n"
    "  facet normal 0 0 1\n"
    "    outer loop\n"
    "      vertex 0 0 0\n"
    "      vertex 1 0 0\n"
    "      vertex 1 1 0\n"
    "    endloop\n"
    "  endfacet\n"
    "  facet normal 0 0 0\n"
    "    outer loop\n"
    "      vertex 0 0 0\n"
    "      vertex 0 0 0\n"
    "      vertex 1 0 0\n"
    "    endloop\n"
    "  endfacet\n"
    "  facet normal 0 0 1\n"
    "    outer loop\n"
    "      vertex 0 0 0\n"
    "      vertex 1 1 0\n"
    "      vertex 0 1 0\n"
    "    endloop\n"
    "  endfacet\n"
    "endsolid two\n";

std::string with_line_ends(const std::string& lf, const std::string& end) {
  std::string out;
  for (char c : lf) out += c == '\n' ? end : std::string(1, c);
  return out;
}

struct LinesCase {
  std::string name;
  std::string format;         // obj, off, ply, stl
  std::string bytes;          // the file
  std::vector<std::uint32_t> kept;  // the file faces the mesh keeps, if known here; else empty
};

std::vector<LinesCase> cases() {
  std::vector<LinesCase> out;
  const std::tuple<const char*, const char*, const char*, std::vector<std::uint32_t>> written[] = {
      {"obj", "obj", kObj, {1, 2}},
      {"off", "off", kOff, {1, 2}},
      {"ply", "ply", kPly, {1}},
      {"stl", "stl", kStl, {0, 2}}};
  for (const auto& [name, format, text, kept] : written)
    for (const auto& [end_name, end] : {std::pair{"Lf", "\n"}, {"Crlf", "\r\n"}, {"Cr", "\r"}})
      out.push_back({std::string(name) + end_name, format, with_line_ends(text, end), kept});
  for (const char* file :
       {"obj_crlf.obj", "obj_cr.obj", "obj_features.obj", "fix_too_few.obj", "ok_cube.obj",
        "fix_nonmanifold_edge.obj", "fix_flipped_tetra.obj", "ok_forward_reference.obj",
        "ok_cube.off", "ok_counts_on_header.off", "fix_off_repeat.off", "ok_cube_ascii.ply",
        "ok_face_before_vertex_normals_ascii.ply", "ok_cube_ascii.stl",
        "fix_stl_degenerate.stl"}) {
    std::string name;
    for (const char* p = file; *p; ++p) name += std::isalnum((unsigned char)*p) ? *p : '_';
    const std::string f = file;
    out.push_back({name, f.substr(f.rfind('.') + 1), slurp(data(file)), {}});
  }
  return out;
}

// Named in test output by its name, not its bytes.
void PrintTo(const LinesCase& c, std::ostream* os) {
  *os << c.name;
}

class FileLines : public ::testing::TestWithParam<LinesCase> {};

TEST_P(FileLines, everyFaceAndVertexIsOnItsLineInTheFile) {
  const LinesCase& c = GetParam();
  ASSERT_FALSE(c.bytes.empty()) << c.name;
  const LoadedMesh m = meshlit::read_mesh_bytes(c.bytes, c.format, c.name);
  const Expected e = predict(c.format, c.bytes);
  ASSERT_EQ(e.face.size(), m.report.faces_in_file);  // the prediction reads the file whole
  ASSERT_EQ(e.vertex.size(), m.file_vertex_count);
  EXPECT_EQ(m.face_line, e.face);
  EXPECT_EQ(m.vertex_line, e.vertex);
  EXPECT_EQ(meshlit::why_no_lines(m), "");
  if (!c.kept.empty()) {
    EXPECT_EQ(m.file_face, c.kept);
  }

  // What the probe is told for every face of the mesh and each of its corners: the file's
  // face and its line; the file's vertex (the place of the mesh's, a copy's original) and its.
  for (const Mesh::FaceHandle f : m.mesh.faces()) {
    for (const Mesh::VertexHandle v : m.mesh.fv_range(f)) {
      const FilePlace p = meshlit::file_place(m, std::size_t(f.idx()), std::size_t(v.idx()));
      EXPECT_EQ(p.face, m.file_face[std::size_t(f.idx())]);
      ASSERT_LT(p.face, e.face.size());
      EXPECT_EQ(p.face_line, e.face[p.face]) << "mesh face " << f.idx();
      ASSERT_LT(p.vertex, m.file_vertex_count);
      EXPECT_EQ(m.mesh.point(Mesh::VertexHandle(int(p.vertex))), m.mesh.point(v));
      EXPECT_EQ(p.vertex_line, e.vertex[p.vertex]) << "mesh vertex " << v.idx();
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Formats, FileLines, ::testing::ValuesIn(cases()),
                         [](const ::testing::TestParamInfo<LinesCase>& info) {
                           return info.param.name;
                         });

// The written OFF's last face is kept with copies of its vertices: they carry the line of the
// vertex they copy.
TEST(FileLinesCopies, aCopiedVertexHasItsOriginalsLine) {
  const LoadedMesh m = meshlit::read_mesh_bytes(kOff, "off", "off");
  ASSERT_GT(m.mesh.n_vertices(), m.file_vertex_count);
  ASSERT_EQ(m.report.faces_split_off, 1u);
  const std::size_t copy = m.file_vertex_count;  // the first copy
  const FilePlace p = meshlit::file_place(m, 1, copy);
  EXPECT_EQ(p.face, 2u);
  EXPECT_EQ(p.face_line, 13u);
  EXPECT_EQ(p.vertex_line, 6u + p.vertex);  // vertices on lines 6 to 9
}

struct NoLinesCase {
  const char* file;
  const char* why;
};
void PrintTo(const NoLinesCase& c, std::ostream* os) {
  *os << c.file;
}
class NoLines : public ::testing::TestWithParam<NoLinesCase> {};

TEST_P(NoLines, formatsWithoutLinesHaveNoneAndSayWhy) {
  const LoadedMesh m = meshlit::read_mesh_file(data(GetParam().file));
  EXPECT_TRUE(m.face_line.empty());
  EXPECT_TRUE(m.vertex_line.empty());
  EXPECT_EQ(meshlit::why_no_lines(m), GetParam().why);
  const FilePlace p = meshlit::file_place(m, 0, 0);
  EXPECT_EQ(p.face_line, 0u);
  EXPECT_EQ(p.vertex_line, 0u);
}

INSTANTIATE_TEST_SUITE_P(Formats, NoLines,
                         ::testing::Values(NoLinesCase{"ok_cube_binary_le.ply", "binary PLY"},
                                           NoLinesCase{"ok_cube_binary_be.ply", "binary PLY"},
                                           NoLinesCase{"ok_cube_binary.stl", "binary STL"},
                                           NoLinesCase{"ok_cube.om", "OpenMesh .om, binary"},
                                           NoLinesCase{"ok_polys.vtp", ".vtp, read by VTK"},
                                           NoLinesCase{"ok_strip.vtk", "legacy .vtk, read by VTK"}),
                         [](const ::testing::TestParamInfo<NoLinesCase>& info) {
                           std::string name;
                           for (const char* p = info.param.file; *p; ++p)
                             name += std::isalnum((unsigned char)*p) ? *p : '_';
                           return name;
                         });

TEST(NoLinesInMemory, aMeshMadeInMemoryHasNone) {
  const LoadedMesh m =
      meshlit::mesh_from_polygons({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, {{0, 1, 2}}, "triangle");
  EXPECT_TRUE(m.face_line.empty());
  EXPECT_TRUE(m.vertex_line.empty());
  EXPECT_EQ(meshlit::why_no_lines(m), "made in memory");
}

// --orient builds the mesh again from the file's faces: their lines stay the file's.
TEST(FileLinesOrient, orientingKeepsTheFilesLines) {
  LoadedMesh m = meshlit::read_mesh_file(data("fix_cube_inconsistent_winding.obj"));
  const Lines faces = m.face_line, vertices = m.vertex_line;
  ASSERT_FALSE(faces.empty());
  meshlit::orient_mesh(m);
  ASSERT_GT(m.report.faces_flipped, 0u);
  EXPECT_EQ(m.face_line, faces);
  EXPECT_EQ(m.vertex_line, vertices);
}

}  // namespace
