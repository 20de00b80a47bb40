// meshlit::read_mesh_file (meshio/read.hpp) and write_mesh_file (meshio/write.hpp) on the small
// files in tests/data:
//   - ordinary files: the same mesh as OpenMesh's own readers make of them;
//   - precision: exact doubles where OpenMesh's readers round to float;
//   - OBJ features, VTK polydata;
//   - every bad input: an InputError naming the file and the place;
//   - recoverable faces: the mesh loads and the report counts exactly what changed;
//   - write/read round trips, and writes that fail without leaving or clobbering a file.
// Binary inputs (and obj_crlf.obj) come from tests/data/make_binary.py; run it after changing it.
//
// The tests after "regressions" guard bugs found while writing these tests; each comment
// says what went wrong before the fix.

#include <OpenMesh/Core/IO/MeshIO.hh>  // before any mesh type, as OpenMesh asks
#include <OpenMesh/Core/Mesh/PolyMesh_ArrayKernelT.hh>

#include <sys/resource.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <optional>
#include <ostream>
#include <sstream>
#include <string>
#include <system_error>
#include <tuple>
#include <vector>

#include <gtest/gtest.h>

#include "meshio/errors.hpp"
#include "meshio/info.hpp"
#include "meshio/mesh.hpp"
#include "meshio/normals.hpp"
#include "meshio/read.hpp"
#include "meshio/write.hpp"

#ifndef MESHLIT_TEST_DATA
#error "MESHLIT_TEST_DATA (a string literal: the absolute path of tests/data) must be defined"
#endif

namespace {

namespace fs = std::filesystem;
using meshlit::FaceTable;
using meshlit::InputError;
using meshlit::LoadedMesh;
using meshlit::Mesh;
using meshlit::Vec3d;
using meshlit::Vec3f;
using FloatMesh = OpenMesh::PolyMesh_ArrayKernelT<>;  // OpenMesh's default: float points
using Faces = std::vector<std::vector<std::uint32_t>>;

// ---------------------------------------------------------------- helpers

std::string data(const std::string& name) {
  return std::string(MESHLIT_TEST_DATA) + "/" + name;
}

std::uint64_t bits(double d) {
  std::uint64_t u;
  std::memcpy(&u, &d, sizeof u);
  return u;
}

std::string g9(double x) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.9g", x);
  return buf;
}

std::string joined(const std::vector<std::string>& lines) {
  std::string s;
  for (const std::string& l : lines) s += l + "\n";
  return s;
}

Vec3d point(const LoadedMesh& m, std::size_t v) {
  return m.mesh.point(Mesh::VertexHandle(static_cast<int>(v)));
}

// Faces as lists of mesh vertex indices, each face's corners in its order (face_table's
// order, which is the order the face was given in).
Faces mesh_faces(const Mesh& mesh) {
  const FaceTable t = meshlit::face_table(mesh);
  Faces out(t.face_count());
  for (std::size_t f = 0; f < t.face_count(); ++f)
    for (std::uint32_t c = t.face_start[f]; c < t.face_start[f + 1]; ++c)
      out[f].push_back(t.corner_vertex[c]);
  return out;
}

// The same, every vertex named by its index in the file (LoadedMesh::file_vertex).
Faces file_faces(const LoadedMesh& m) {
  Faces out = mesh_faces(m.mesh);
  for (auto& face : out)
    for (auto& v : face) v = m.file_vertex.at(v);
  return out;
}

// Each face rotated to start at its smallest index (for a format that may not keep the
// first corner).
Faces rotated_to_smallest(Faces faces) {
  for (auto& f : faces) std::rotate(f.begin(), std::min_element(f.begin(), f.end()), f.end());
  return faces;
}

// The positions of each face's vertices, in fv_range order, as doubles: comparable between a
// meshlit::Mesh and an OpenMesh float mesh.
template <class M>
std::vector<std::vector<Vec3d>> face_positions(const M& mesh) {
  std::vector<std::vector<Vec3d>> out;
  for (auto f : mesh.faces()) {
    out.emplace_back();
    for (auto v : mesh.fv_range(f)) {
      const auto& p = mesh.point(v);
      out.back().push_back(Vec3d(double(p[0]), double(p[1]), double(p[2])));
    }
  }
  return out;
}

std::size_t boundary_edges(const Mesh& mesh) {
  std::size_t n = 0;
  for (auto e : mesh.edges()) n += mesh.is_boundary(e) ? 1 : 0;
  return n;
}

// Runs read_mesh_file and returns the InputError it throws; a test failure if it throws
// nothing or something else.
std::optional<InputError> read_error(const std::string& path) {
  try {
    (void)meshlit::read_mesh_file(path);
  } catch (const InputError& e) {
    return e;
  } catch (const std::exception& e) {
    ADD_FAILURE() << path << ": threw an exception that is not an InputError: " << e.what();
    return std::nullopt;
  }
  ADD_FAILURE() << path << ": read without an error";
  return std::nullopt;
}

// Every mesh vertex past the file's own is a copy made for a face OpenMesh refused: it maps
// back (file_vertex) to a file vertex, at the very same position.
void expect_copies_map_back(const LoadedMesh& m) {
  ASSERT_EQ(m.file_vertex.size(), m.mesh.n_vertices());
  EXPECT_EQ(m.mesh.n_vertices(), m.file_vertex_count + m.report.vertices_duplicated);
  for (std::size_t v = 0; v < m.mesh.n_vertices(); ++v) {
    const std::uint32_t fv = m.file_vertex[v];
    if (v < m.file_vertex_count) {
      EXPECT_EQ(fv, v) << "a file vertex maps to itself";
      continue;
    }
    ASSERT_LT(fv, m.file_vertex_count) << "copy " << v;
    for (int k = 0; k < 3; ++k)
      EXPECT_EQ(bits(point(m, v)[k]), bits(point(m, fv)[k])) << "copy " << v << " of " << fv;
  }
}

void expect_same_points_bitwise(const LoadedMesh& a, const LoadedMesh& b) {
  ASSERT_EQ(a.mesh.n_vertices(), b.mesh.n_vertices());
  for (std::size_t v = 0; v < a.mesh.n_vertices(); ++v)
    for (int k = 0; k < 3; ++k)
      EXPECT_EQ(bits(point(a, v)[k]), bits(point(b, v)[k]))
          << "vertex " << v << " coordinate " << k << ": " << point(a, v)[k] << " vs "
          << point(b, v)[k];
}

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

void write_text(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
}

// A fresh directory under ::testing::TempDir() for one test (ctest runs tests in parallel
// processes), removed afterwards.
class ScratchDir {
 public:
  ScratchDir() {
    const ::testing::TestInfo* info = ::testing::UnitTest::GetInstance()->current_test_info();
    std::string name = std::string("meshlit_read_test_") + info->test_suite_name() + "_" +
                       info->name() + "_" + std::to_string(::getpid());
    for (char& ch : name)
      if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
    path_ = fs::path(::testing::TempDir()) / name;
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~ScratchDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;

  std::string file(const std::string& name) const { return (path_ / name).string(); }
  // The names of the directory's entries, sorted.
  std::vector<std::string> names() const {
    std::vector<std::string> out;
    for (const auto& e : fs::directory_iterator(path_)) out.push_back(e.path().filename().string());
    std::sort(out.begin(), out.end());
    return out;
  }

 private:
  fs::path path_;
};

// The cube of tests/data/ok_cube.* (side 1.25, every coordinate exact in float).
const std::vector<Vec3d>& cube_points() {
  static const std::vector<Vec3d> p = {
      Vec3d(0.5, -1.25, 2.5),  Vec3d(1.75, -1.25, 2.5),  Vec3d(1.75, 0, 2.5),  Vec3d(0.5, 0, 2.5),
      Vec3d(0.5, -1.25, 3.75), Vec3d(1.75, -1.25, 3.75), Vec3d(1.75, 0, 3.75), Vec3d(0.5, 0, 3.75)};
  return p;
}
const Faces kCubeQuads = {{0, 3, 2, 1}, {4, 5, 6, 7}, {0, 1, 5, 4},
                          {2, 3, 7, 6}, {0, 4, 7, 3}, {1, 2, 6, 5}};

std::string test_name(const char* file) {
  std::string s = file;
  for (char& ch : s)
    if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
  return s;
}

// ---------------------------------------------------------------- ordinary files vs OpenMesh

struct OrdinaryCase {
  const char* file;
  const char* format;  // LoadedMesh::format
  std::size_t vertices, faces;
};
void PrintTo(const OrdinaryCase& c, std::ostream* os) {
  *os << c.file;
}

const OrdinaryCase kOrdinary[] = {
    {"ok_cube.obj", "obj", 8, 6},
    {"ok_cube.off", "off", 8, 6},
    {"ok_cube_ascii.ply", "ply-ascii", 8, 6},
    {"ok_cube_binary_le.ply", "ply-binary-le", 8, 6},
    {"ok_cube_binary_be.ply", "ply-binary-be", 8, 6},
    {"ok_cube_binary_be_float.ply", "ply-binary-be", 8, 6},
    {"ok_cube_ascii.stl", "stl", 8, 12},
    {"ok_cube_binary.stl", "stl", 8, 12},
    {"ok_cube.om", "om", 8, 6},             // as OpenMesh 9.0 writes it (format 2.2)
    {"ok_cube_attributes.om", "om", 8, 6},  // with chunks meshlit skips
    {"ok_cube_v1.om", "om", 8, 6},          // faces as index lists (format 1.2)
};

class OpenMeshAgrees : public ::testing::TestWithParam<OrdinaryCase> {};

TEST_P(OpenMeshAgrees, SameCountsCoordinatesAndFaceVertexOrder) {
  const OrdinaryCase& c = GetParam();
  const std::string path = data(c.file);
  const LoadedMesh ours = meshlit::read_mesh_file(path);
  FloatMesh theirs;
  ASSERT_TRUE(OpenMesh::IO::read_mesh(theirs, path)) << "OpenMesh cannot read " << path;

  EXPECT_EQ(ours.format, c.format);
  EXPECT_EQ(ours.mesh.n_vertices(), c.vertices);
  EXPECT_EQ(ours.mesh.n_faces(), c.faces);
  ASSERT_EQ(ours.mesh.n_vertices(), theirs.n_vertices());
  ASSERT_EQ(ours.mesh.n_faces(), theirs.n_faces());

  for (std::size_t v = 0; v < ours.mesh.n_vertices(); ++v) {
    const Vec3d p = point(ours, v);
    const Vec3f q = theirs.point(FloatMesh::VertexHandle(static_cast<int>(v)));
    for (int k = 0; k < 3; ++k) {
      EXPECT_EQ(static_cast<float>(p[k]), q[k]) << "vertex " << v << " coordinate " << k;
      EXPECT_EQ(p[k], static_cast<double>(q[k]))
          << "vertex " << v << " coordinate " << k << " (the coordinates are exact in float)";
    }
  }
  EXPECT_EQ(face_positions(ours.mesh), face_positions(theirs));

  EXPECT_EQ(ours.file_vertex_count, c.vertices);
  EXPECT_EQ(ours.report.faces_in_file, c.faces);
  EXPECT_FALSE(ours.report.changed()) << joined(ours.report.messages);
  EXPECT_TRUE(ours.report.messages.empty()) << joined(ours.report.messages);
  EXPECT_EQ(boundary_edges(ours.mesh), 0u) << "the cube is closed";
}

INSTANTIATE_TEST_SUITE_P(Cube, OpenMeshAgrees, ::testing::ValuesIn(kOrdinary),
                         [](const ::testing::TestParamInfo<OrdinaryCase>& info) {
                           return test_name(info.param.file);
                         });

TEST(ReadCube, EveryQuadFormatGivesTheSameDoubles) {
  for (const char* file : {"ok_cube.obj", "ok_cube.off", "ok_cube_ascii.ply",
                           "ok_cube_binary_le.ply", "ok_cube_binary_be.ply",
                           "ok_cube_binary_be_float.ply"}) {
    SCOPED_TRACE(file);
    const LoadedMesh m = meshlit::read_mesh_file(data(file));
    ASSERT_EQ(m.mesh.n_vertices(), cube_points().size());
    for (std::size_t v = 0; v < cube_points().size(); ++v) EXPECT_EQ(point(m, v), cube_points()[v]);
    EXPECT_EQ(file_faces(m), kCubeQuads);
    EXPECT_EQ(m.file_face, (std::vector<std::uint32_t>{0, 1, 2, 3, 4, 5}));
    EXPECT_TRUE(m.file_corner_normals.empty());
  }
}

TEST(ReadCube, StlCornersAreWeldedIntoEightVertices) {
  std::vector<std::vector<Vec3d>> fans;  // each quad as the fan (a b c) (a c d)
  for (const auto& q : kCubeQuads) {
    fans.push_back({cube_points()[q[0]], cube_points()[q[1]], cube_points()[q[2]]});
    fans.push_back({cube_points()[q[0]], cube_points()[q[2]], cube_points()[q[3]]});
  }
  for (const char* file : {"ok_cube_ascii.stl", "ok_cube_binary.stl"}) {
    SCOPED_TRACE(file);
    const LoadedMesh m = meshlit::read_mesh_file(data(file));
    EXPECT_EQ(m.mesh.n_vertices(), 8u);
    EXPECT_EQ(face_positions(m.mesh), fans);
  }
}

// ---------------------------------------------------------------- precision

TEST(ReadPrecision, KeepsTheDoubleNearestToTheText) {
  const LoadedMesh m = meshlit::read_mesh_file(data("precision_1e6.obj"));
  ASSERT_EQ(m.mesh.n_vertices(), 3u);
  for (int v = 0; v < 3; ++v) {
    SCOPED_TRACE(v);
    EXPECT_EQ(point(m, v)[v], 1000000.1);
    EXPECT_NE(point(m, v)[v], 1000000.125) << "rounded through float";
  }
}

// Why meshlit has its own readers: OpenMesh 9.0's OBJ reader parses into float, even when the
// mesh it fills has double points.
TEST(ReadPrecision, OpenMeshsReaderRoundsThroughFloat) {
  const std::string path = data("precision_1e6.obj");
  FloatMesh f;
  ASSERT_TRUE(OpenMesh::IO::read_mesh(f, path));
  const Vec3f pf = f.point(FloatMesh::VertexHandle(0));
  EXPECT_EQ(pf[0], 1000000.125f);
  EXPECT_NE(static_cast<double>(pf[0]), 1000000.1);

  Mesh d;  // meshlit's double mesh, filled by OpenMesh's reader
  ASSERT_TRUE(OpenMesh::IO::read_mesh(d, path));
  const Vec3d pd = d.point(Mesh::VertexHandle(0));
  EXPECT_NE(pd[0], 1000000.1);
  EXPECT_EQ(pd[0], 1000000.125);
}

TEST(ReadPrecision, SliverFarFromTheOriginKeepsItsShape) {
  const std::string path = data("precision_sliver.obj");
  const LoadedMesh m = meshlit::read_mesh_file(path);
  ASSERT_EQ(m.mesh.n_vertices(), 3u);
  ASSERT_EQ(m.mesh.n_faces(), 1u);
  EXPECT_EQ(point(m, 0), Vec3d(1000000.1, 1000000.2, 1000000.3));
  EXPECT_EQ(point(m, 1), Vec3d(1000000.11, 1000000.2, 1000000.3));
  EXPECT_EQ(point(m, 2), Vec3d(1000000.1, 1000000.21, 1000000.3));

  const FaceTable t = meshlit::face_table(m.mesh);
  std::vector<Vec3d> fn;
  meshlit::compute_face_normals<double>(t, meshlit::FaceNormalMethod::newell, fn);
  ASSERT_EQ(fn.size(), 1u);
  EXPECT_NEAR(fn[0][0], 0.0, 1e-12);
  EXPECT_NEAR(fn[0][1], 0.0, 1e-12);
  EXPECT_NEAR(fn[0][2], 1.0, 1e-12) << "counter-clockwise seen from +z";

  // In float the three corners are one point and the triangle is gone.
  FloatMesh f;
  ASSERT_TRUE(OpenMesh::IO::read_mesh(f, path));
  ASSERT_EQ(f.n_vertices(), 3u);
  EXPECT_EQ(f.point(FloatMesh::VertexHandle(0)), f.point(FloatMesh::VertexHandle(1)));
  EXPECT_EQ(f.point(FloatMesh::VertexHandle(0)), f.point(FloatMesh::VertexHandle(2)));
}

// ---------------------------------------------------------------- OBJ features

const std::vector<Vec3d>& features_points() {
  static const std::vector<Vec3d> p = {Vec3d(0, 0, 0), Vec3d(1, 0, 0), Vec3d(1, 1, 0),
                                       Vec3d(0, 1, 0), Vec3d(2, 0, 0), Vec3d(2, 1, 0),
                                       Vec3d(1, 2, 0)};
  return p;
}

TEST(ReadObj, CommentsGroupsMaterialsTexturesPlusSignsAndRelativeIndices) {
  const LoadedMesh m = meshlit::read_mesh_file(data("obj_features.obj"));
  EXPECT_EQ(m.format, "obj");
  ASSERT_EQ(m.mesh.n_vertices(), features_points().size());
  for (std::size_t v = 0; v < features_points().size(); ++v)
    EXPECT_EQ(point(m, v), features_points()[v]) << "vertex " << v;
  // face 0: 1/1/1 2/2/1 3/3/2 4/4/2;  face 1: -5//-1 -2//-1 -1//-2 -4//-3 (6 vertices so far);
  // face 2: 4//3 3//1 7//2.
  EXPECT_EQ(file_faces(m), (Faces{{0, 1, 2, 3}, {1, 4, 5, 2}, {3, 2, 6}}));
  EXPECT_EQ(m.report.faces_in_file, 3u);
  EXPECT_FALSE(m.report.changed());
  EXPECT_TRUE(m.report.messages.empty()) << joined(m.report.messages);
  EXPECT_EQ(m.mesh.n_edges(), 9u);
  EXPECT_EQ(boundary_edges(m.mesh), 7u) << "three faces sharing two edges: one patch";
}

TEST(ReadObj, CornerNormalsFollowTheFacesCorners) {
  const LoadedMesh m = meshlit::read_mesh_file(data("obj_features.obj"));
  const Vec3d n1(0, 0, 1), n2(0, 0.6, 0.8), n3(0.6, 0, 0.8);  // vn 2 is written "0 0.6 +0.8"
  EXPECT_EQ(m.file_corner_normals,
            (std::vector<Vec3d>{n1, n1, n2, n2, n3, n3, n2, n1, n3, n1, n2}));
}

TEST(ReadObj, CrlfLineEndingsReadLikeLf) {
  const std::string bytes = meshlit::read_file_bytes(data("obj_crlf.obj"));
  ASSERT_NE(bytes.find("\r\n"), std::string::npos)
      << "obj_crlf.obj lost its CRLF line endings (see tests/data/.gitattributes; "
         "make_binary.py writes it)";
  const LoadedMesh crlf = meshlit::read_mesh_file(data("obj_crlf.obj"));
  const LoadedMesh lf = meshlit::read_mesh_file(data("obj_features.obj"));
  expect_same_points_bitwise(crlf, lf);
  EXPECT_EQ(file_faces(crlf), file_faces(lf));
  EXPECT_EQ(crlf.file_corner_normals, lf.file_corner_normals);
  EXPECT_EQ(crlf.report.faces_in_file, lf.report.faces_in_file);
  EXPECT_TRUE(crlf.report.messages.empty()) << joined(crlf.report.messages);
}

TEST(ReadObj, OldMacLineEndingsReadLikeLf) {
  const std::string bytes = meshlit::read_file_bytes(data("obj_cr.obj"));
  ASSERT_EQ(bytes.find('\n'), std::string::npos) << "obj_cr.obj has a '\\n' (make_binary.py)";
  ASSERT_NE(bytes.find('\r'), std::string::npos);
  // Its first line, a comment, used to be the whole file: "no faces: the mesh is empty".
  const LoadedMesh cr = meshlit::read_mesh_file(data("obj_cr.obj"));
  const LoadedMesh lf = meshlit::read_mesh_file(data("obj_features.obj"));
  expect_same_points_bitwise(cr, lf);
  EXPECT_EQ(file_faces(cr), file_faces(lf));
  EXPECT_EQ(cr.file_corner_normals, lf.file_corner_normals);
  EXPECT_EQ(cr.material_library, lf.material_library);
  EXPECT_TRUE(cr.report.messages.empty()) << joined(cr.report.messages);
}

// `text` with every "\n" written as `eol`; only up to and including the line of end_header
// when `header_only` (a binary PLY's body keeps its bytes).
std::string with_line_ends(const std::string& text, const std::string& eol, bool header_only) {
  std::size_t stop = text.size();
  if (header_only) stop = text.find("end_header\n") + std::strlen("end_header\n");
  std::string out;
  for (std::size_t i = 0; i < stop; ++i) out += text[i] == '\n' ? eol : std::string(1, text[i]);
  return out + text.substr(stop);
}

struct LineEndCase {
  const char* name;
  const char* file;
  const char* format;  // for read_mesh_bytes
  bool header_only;
};
void PrintTo(const LineEndCase& c, std::ostream* os) {
  *os << c.file;
}

const LineEndCase kLineEnds[] = {
    {"obj", "obj_features.obj", "obj", false},
    {"off", "ok_cube.off", "off", false},
    {"plyAscii", "ok_cube_ascii.ply", "ply", false},
    {"plyAsciiFacesFirst", "ok_face_before_vertex_normals_ascii.ply", "ply", false},
    {"plyBinaryHeader", "ok_cube_binary_le.ply", "ply", true},
    {"stlAscii", "ok_cube_ascii.stl", "stl", false},
};

class LineEnds : public ::testing::TestWithParam<LineEndCase> {};

// Every text format (and a binary PLY's header) with CR-only and CRLF line ends: the same
// mesh as with LF, the same line numbers in messages.
TEST_P(LineEnds, crAndCrlfReadLikeLf) {
  const LineEndCase& c = GetParam();
  const std::string lf_bytes = read_text(data(c.file));
  ASSERT_EQ(lf_bytes.find('\r'), std::string::npos);
  const LoadedMesh lf = meshlit::read_mesh_bytes(lf_bytes, c.format, c.file);
  for (const char* eol : {"\r", "\r\n"}) {
    SCOPED_TRACE(eol[1] ? "CRLF" : "CR");
    const LoadedMesh m =
        meshlit::read_mesh_bytes(with_line_ends(lf_bytes, eol, c.header_only), c.format, c.file);
    expect_same_points_bitwise(m, lf);
    EXPECT_EQ(file_faces(m), file_faces(lf));
    EXPECT_EQ(m.file_corner_normals, lf.file_corner_normals);
    EXPECT_EQ(m.report.messages, lf.report.messages);
  }
}

INSTANTIATE_TEST_SUITE_P(Files, LineEnds, ::testing::ValuesIn(kLineEnds),
                         [](const ::testing::TestParamInfo<LineEndCase>& info) {
                           return std::string(info.param.name);
                         });

// Errors name the same line whatever the line ends.
TEST(LineEnds, errorsNameTheSameLineWithCrOrCrlf) {
  const std::pair<const char*, const char*> files[] = {{"bad_nan.obj", "obj"},
                                                       {"bad_truncated.off", "off"},
                                                       {"bad_face_index.ply", "ply"},
                                                       {"bad_four_vertices.stl", "stl"}};
  for (const auto& [file, format] : files) {
    const std::string lf_bytes = read_text(data(file));
    std::string lf_place;
    try {
      (void)meshlit::read_mesh_bytes(lf_bytes, format, file);
    } catch (const InputError& e) {
      lf_place = e.place();
    }
    ASSERT_NE(lf_place.find("line "), std::string::npos) << file;
    for (const char* eol : {"\r", "\r\n"}) {
      SCOPED_TRACE(std::string(file) + (eol[1] ? " CRLF" : " CR"));
      try {
        (void)meshlit::read_mesh_bytes(with_line_ends(lf_bytes, eol, false), format, file);
        ADD_FAILURE() << "read without an error";
      } catch (const InputError& e) {
        EXPECT_EQ(e.place(), lf_place) << e.what();
      }
    }
  }
}

// Files as real tools write them, which a hostile-input hunt found misread (each case: the
// text, and the faces' corners as the file means them, 0-based).
struct WrittenAs {
  const char* name;
  const char* format;
  std::string text;
  std::vector<std::vector<std::uint32_t>> faces;
  std::size_t vertices;
};

std::string stl_facets(const char* solid, const char* facet, const char* vertex) {
  std::string s = std::string(solid) + " x\n";
  for (const char* tri : {"0 0 0|1 0 0|0 1 0", "1 0 0|1 1 0|0 1 0"}) {
    s += std::string(facet) + " normal 0 0 1\nouter loop\n";
    std::string t = tri;
    for (std::size_t a = 0, b; a <= t.size(); a = b + 1) {
      b = t.find('|', a);
      if (b == std::string::npos) b = t.size();
      s += std::string(vertex) + " " + t.substr(a, b - a) + "\n";
    }
    s += "endloop\nendfacet\n";
  }
  return s + "endsolid x\n";
}

const std::string kSquare = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n";

const WrittenAs kWrittenAs[] = {
    // Was: the first keyword read as "\xEF\xBB\xBFv", the first vertex lost, and the face
    // drawn on the next three.
    {"objByteOrderMark", "obj", "\xEF\xBB\xBF" + kSquare + "f 1 2 3\n", {{0, 1, 2}}, 4},
    // Was: "1/" skipped the space and took 2 as its texture index: the quad read as 1 4 3.
    {"objCornerEndingInASlash", "obj", kSquare + "f 1/ 2 3 4\n", {{0, 1, 2, 3}}, 4},
    // Was: refused ("malformed face corner '#x'"), where "v 1 0 0#c" loaded.
    {"objCommentRightAfterACorner", "obj", kSquare + "f 1 2 3#x\n", {{0, 1, 2}}, 4},
    // Was: refused at the backslash; the OBJ specification continues the line.
    {"objFaceContinuedOnTheNextLine", "obj", kSquare + "f 1 2 \\\n  3 4\n", {{0, 1, 2, 3}}, 4},
    {"objFaceContinuedTwice", "obj", kSquare + "f 1 \\\n2 \\\n 3 4\n", {{0, 1, 2, 3}}, 4},
    // Was: "expected a vertex index, found 'end of line'" (the cursor read past the file's end).
    {"objFaceContinuedAtTheEndOfTheFile", "obj", kSquare + "f 1 2 3 \\\n", {{0, 1, 2}}, 4},
    // Were: read as binary and refused ("declares 824193056 triangles").
    {"stlAsciiInCapitals", "stl", stl_facets("SOLID", "FACET", "VERTEX"), {{0, 1, 2}, {1, 3, 2}}, 4},
    {"stlAsciiAfterSpaces", "stl", "  \n " + stl_facets("solid", "facet", "vertex"),
     {{0, 1, 2}, {1, 3, 2}}, 4},
    {"stlAsciiByteOrderMark", "stl", "\xEF\xBB\xBF" + stl_facets("solid", "facet", "vertex"),
     {{0, 1, 2}, {1, 3, 2}}, 4},
    // Was: refused ("face vertex count 4 is out of range" with 3 vertices); OBJ and PLY repair
    // the same face, and so does OFF now.
    {"offFaceWithMoreCornersThanTheFileHasVertices", "off",
     "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n4 0 1 2 2\n", {{0, 1, 2}}, 3},
    {"offByteOrderMark", "off", "\xEF\xBB\xBFOFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n", {{0, 1, 2}}, 3},
    {"offTextureAndColourPrefixes", "off", "STCOFF\n3 1 0\n0 0 0 1 1 1 1 0 0\n1 0 0 1 1 1 1 1 0\n"
     "0 1 0 1 1 1 1 0 1\n3 0 1 2\n", {{0, 1, 2}}, 3},
};

class FileAsWritten : public ::testing::TestWithParam<WrittenAs> {};

TEST_P(FileAsWritten, readsTheFacesTheFileMeans) {
  const WrittenAs& w = GetParam();
  const LoadedMesh m = meshlit::read_mesh_bytes(w.text, w.format, std::string(w.name) + "." + w.format);
  EXPECT_EQ(m.file_vertex_count, w.vertices);
  std::vector<std::vector<std::uint32_t>> faces;
  for (std::size_t f = 0; f + 1 < m.face_start.size(); ++f)
    faces.emplace_back(m.corner_vertex.begin() + m.face_start[f],
                       m.corner_vertex.begin() + m.face_start[f + 1]);
  EXPECT_EQ(faces, w.faces) << joined(m.report.messages);
}

INSTANTIATE_TEST_SUITE_P(Hunt, FileAsWritten, ::testing::ValuesIn(kWrittenAs),
                         [](const auto& info) { return std::string(info.param.name); });

// PLY triangle strips (a "tristrips" element, -1 between strips), as MeshLab reads them: were
// read as no faces at all ("the mesh is empty"), or dropped without a word beside a face element.
std::string ply_strips(const std::string& strips_line, const std::string& faces = "") {
  return "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
         "property float z\n" +
         std::string(faces.empty() ? "" : "element face 1\nproperty list uchar int vertex_indices\n") +
         "element tristrips 1\nproperty list int int vertex_indices\nend_header\n"
         "0 0 0\n1 0 0\n0 1 0\n1 1 0\n" + faces + strips_line + "\n";
}
const WrittenAs kStrips[] = {
    {"plyOneStrip", "ply", ply_strips("4 0 1 2 3"), {{0, 1, 2}, {1, 3, 2}}, 4},
    {"plyTwoStripsBetweenMinusOne", "ply", ply_strips("7 0 1 2 -1 1 3 2"), {{0, 1, 2}, {1, 3, 2}}, 4},
    {"plyStripsAfterAFace", "ply", ply_strips("3 1 3 2", "3 0 1 2\n"), {{0, 1, 2}, {1, 3, 2}}, 4},
};
INSTANTIATE_TEST_SUITE_P(Strips, FileAsWritten, ::testing::ValuesIn(kStrips),
                         [](const auto& info) { return std::string(info.param.name); });


// A binary STL with bytes after its last triangle is read, and the report says how many.
TEST(FileAsWritten, binaryStlWithTrailingBytesIsReadAndSaid) {
  std::string stl(80, ' ');
  const std::uint32_t count = 1;
  stl.append(reinterpret_cast<const char*>(&count), 4);
  const float tri[12] = {0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 0};
  stl.append(reinterpret_cast<const char*>(tri), sizeof tri);
  stl.append(2, '\0');
  stl.append(7, 'x');  // padding
  const LoadedMesh m = meshlit::read_mesh_bytes(stl, "stl", "padded.stl");
  EXPECT_EQ(m.mesh.n_faces(), 1u);
  ASSERT_EQ(m.report.messages.size(), 1u);
  EXPECT_NE(m.report.messages[0].find("7 bytes after the last of the 1 triangles"), std::string::npos)
      << m.report.messages[0];
}

// The same strips in binary, big-endian, and the report saying what became of them.
TEST(FileAsWritten, binaryPlyStripsAreSplitAndSaid) {
  std::string ply = "ply\nformat binary_big_endian 1.0\nelement vertex 4\nproperty float x\n"
                    "property float y\nproperty float z\nelement tristrips 1\n"
                    "property list int int vertex_indices\nend_header\n";
  auto be32 = [&](std::uint32_t u) {
    for (int k = 3; k >= 0; --k) ply.push_back(char((u >> (8 * k)) & 0xff));
  };
  for (float v : {0.f, 0.f, 0.f, 1.f, 0.f, 0.f, 0.f, 1.f, 0.f, 1.f, 1.f, 0.f}) {
    std::uint32_t u;
    std::memcpy(&u, &v, 4);
    be32(u);
  }
  be32(4);
  for (int i : {0, 1, 2, 3}) be32(std::uint32_t(i));
  const LoadedMesh m = meshlit::read_mesh_bytes(ply, "ply", "strips.ply");
  ASSERT_EQ(m.mesh.n_faces(), 2u);
  EXPECT_EQ(m.report.triangle_strips_split, 1u);
  ASSERT_EQ(m.report.messages.size(), 1u);
  EXPECT_EQ(m.report.messages[0], "tristrips strip 0: 2 triangles");
}

// The same with a header that starts with "solid", as SolidWorks writes them: still binary,
// since no facet follows (it was refused as "neither ASCII nor binary STL").
TEST(FileAsWritten, binaryStlWhoseHeaderSaysSolidWithTrailingBytesIsRead) {
  std::string stl = "solid SolidWorks part";
  stl.resize(80, ' ');
  const std::uint32_t count = 1;
  stl.append(reinterpret_cast<const char*>(&count), 4);
  const float tri[12] = {0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 0};
  stl.append(reinterpret_cast<const char*>(tri), sizeof tri);
  stl.append(2, '\0');
  stl.append(7, 'x');
  const LoadedMesh m = meshlit::read_mesh_bytes(stl, "stl", "padded.stl");
  EXPECT_EQ(m.mesh.n_faces(), 1u);
}

// Still refused, with the place: a corner "1//" with no normal index (it took the next corner's
// index before), and an OFF keyword with its prefixes out of order or repeated.
TEST(FileAsWritten, malformedCornersAndHeadersAreStillRefused) {
  for (const auto& [text, format, cause] :
       {std::tuple{kSquare + "f 1// 2 3\n", "obj", "expected a normal index"},
        std::tuple{std::string("NNNOFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n"), "off", "not an OFF header"},
        std::tuple{std::string("NCOFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n"), "off", "not an OFF header"}}) {
    try {
      meshlit::read_mesh_bytes(text, format, "bad");
      ADD_FAILURE() << "accepted: " << text;
    } catch (const meshlit::InputError& e) {
      EXPECT_NE(std::string(e.what()).find(cause), std::string::npos) << e.what();
      EXPECT_NE(e.place(), "") << e.what();
    }
  }
}

// ---------------------------------------------------------------- PLY elements in any order

// The normal each cube vertex has in ok_face_before_vertex_normals_*.ply and cube_ply(): the
// signs of its corner, seen from the cube's centre.
Vec3d cube_corner_sign(std::size_t v) {
  const Vec3d centre(1.125, -0.625, 3.125);
  Vec3d n;
  for (int k = 0; k < 3; ++k) n[k] = cube_points()[v][k] < centre[k] ? -1.0 : 1.0;
  return n;
}

// file_corner_normals of the cube read with those normals: each quad's corners in order.
std::vector<Vec3d> cube_corner_normals() {
  std::vector<Vec3d> out;
  for (const auto& q : kCubeQuads)
    for (std::uint32_t v : q) out.push_back(cube_corner_sign(v));
  return out;
}

void expect_cube_with_corner_normals(const LoadedMesh& m) {
  ASSERT_EQ(m.mesh.n_vertices(), cube_points().size());
  for (std::size_t v = 0; v < cube_points().size(); ++v) EXPECT_EQ(point(m, v), cube_points()[v]);
  EXPECT_EQ(file_faces(m), kCubeQuads);
  EXPECT_EQ(m.file_face, (std::vector<std::uint32_t>{0, 1, 2, 3, 4, 5}));
  EXPECT_EQ(m.file_corner_normals, cube_corner_normals());
  EXPECT_FALSE(m.report.changed()) << joined(m.report.messages);
}

// The cube as a PLY in memory: `format` as in its header, the elements in `order` (some of
// "vertex", "face" and "edge", an element the reader skips), each vertex x y z nx ny nz in
// float, the face lists' counts of `count_type` ("uchar" takes the reader's direct path for
// binary faces, "uint" its general one) and int32 indices.
std::string cube_ply(const std::string& format, const std::vector<std::string>& order,
                     const std::string& count_type) {
  const bool ascii = format == "ascii";
  const bool swap = (format == "binary_big_endian") != (__BYTE_ORDER__ == __ORDER_BIG_ENDIAN__);
  std::string head = "ply\nformat " + format + " 1.0\n", body;
  auto put = [&](const void* p, std::size_t n) {
    std::string b(static_cast<const char*>(p), n);
    if (swap) std::reverse(b.begin(), b.end());
    body += b;
  };
  auto put_float = [&](double x) {
    const float f = static_cast<float>(x);
    if (ascii)
      body += g9(x) + " ";
    else
      put(&f, 4);
  };
  auto put_int = [&](std::uint32_t i, const std::string& type) {
    const std::uint8_t u8 = static_cast<std::uint8_t>(i);
    if (ascii)
      body += std::to_string(i) + " ";
    else if (type == "uchar")
      put(&u8, 1);
    else
      put(&i, 4);
  };
  auto end_entry = [&] {
    if (ascii) body += "\n";
  };
  for (const std::string& e : order) {
    if (e == "vertex") {
      head += "element vertex 8\n";
      for (const char* p : {"x", "y", "z", "nx", "ny", "nz"})
        head += std::string("property float ") + p + "\n";
      for (std::size_t v = 0; v < 8; ++v) {
        for (int k = 0; k < 3; ++k) put_float(cube_points()[v][k]);
        for (int k = 0; k < 3; ++k) put_float(cube_corner_sign(v)[k]);
        end_entry();
      }
    } else if (e == "face") {
      head += "element face 6\nproperty list " + count_type + " int vertex_indices\n";
      for (const auto& q : kCubeQuads) {
        put_int(std::uint32_t(q.size()), count_type);
        for (std::uint32_t v : q) put_int(v, "int");
        end_entry();
      }
    } else {
      head += "element edge 2\nproperty int vertex1\nproperty int vertex2\n";
      for (std::uint32_t i : {0u, 1u}) {
        put_int(i, "int");
        put_int(i + 1, "int");
        end_entry();
      }
    }
  }
  return head + "end_header\n" + body;
}

struct PlyOrderFileCase {
  const char* name;
  const char* file;
  const char* format;
};
void PrintTo(const PlyOrderFileCase& c, std::ostream* os) {
  *os << c.file;
}

// Faces before vertices, with normals: the faces' corners used to look their normal up
// before any vertex was read (SIGSEGV).
const PlyOrderFileCase kPlyOrderFiles[] = {
    {"faceBeforeVertexWithNormalsAscii", "ok_face_before_vertex_normals_ascii.ply", "ply-ascii"},
    {"faceBeforeVertexWithNormalsBinary", "ok_face_before_vertex_normals_binary.ply",
     "ply-binary-le"},
};

class PlyElementOrder : public ::testing::TestWithParam<PlyOrderFileCase> {};

TEST_P(PlyElementOrder, readsTheCubeWithItsNormals) {
  const PlyOrderFileCase& c = GetParam();
  const LoadedMesh m = meshlit::read_mesh_file(data(c.file));
  EXPECT_EQ(m.format, c.format);
  expect_cube_with_corner_normals(m);
}

INSTANTIATE_TEST_SUITE_P(Files, PlyElementOrder, ::testing::ValuesIn(kPlyOrderFiles),
                         [](const ::testing::TestParamInfo<PlyOrderFileCase>& info) {
                           return std::string(info.param.name);
                         });

// Every order of vertex, face and a skipped element, in every PLY format, by both of the
// binary reader's face paths: the same cube, the same normals.
TEST(PlyElementOrderInMemory, everyOrderEveryFormatReadsTheSameCube) {
  std::vector<std::string> order = {"edge", "face", "vertex"};  // sorted: the first permutation
  int orders = 0;
  do {
    ++orders;
    for (const char* format : {"ascii", "binary_little_endian", "binary_big_endian"}) {
      for (const char* count_type : {"uchar", "uint"}) {
        SCOPED_TRACE(std::string(format) + ", counts " + count_type + ", elements " + order[0] +
                     " " + order[1] + " " + order[2]);
        const LoadedMesh m =
            meshlit::read_mesh_bytes(cube_ply(format, order, count_type), "ply", "cube.ply");
        expect_cube_with_corner_normals(m);
      }
    }
  } while (std::next_permutation(order.begin(), order.end()));
  EXPECT_EQ(orders, 6);
}

// ---------------------------------------------------------------- VTK polydata

TEST(ReadVtk, XmlPolyDataKeepsPolygonsAndDoubles) {
  const LoadedMesh m = meshlit::read_mesh_file(data("ok_polys.vtp"));
  EXPECT_EQ(m.format, "vtp");
  ASSERT_EQ(m.mesh.n_vertices(), 5u);
  EXPECT_EQ(point(m, 0), Vec3d(0, 0, 0));
  EXPECT_EQ(point(m, 1), Vec3d(1.25, 0, 0));
  EXPECT_EQ(point(m, 2), Vec3d(1.25, 1.25, 0));
  EXPECT_EQ(point(m, 3), Vec3d(0, 1.25, 0));
  EXPECT_EQ(point(m, 4), Vec3d(0.1, 2.5, 0.3)) << "Float64 points are kept as doubles";
  EXPECT_EQ(file_faces(m), (Faces{{0, 1, 2, 3}, {3, 2, 4}})) << "the quad stays a quad";
  EXPECT_FALSE(m.report.changed());
  EXPECT_TRUE(m.report.messages.empty()) << joined(m.report.messages);
}

// Valid files in the layouts the checks walk (vtk_check_legacy.cpp, vtk_check_vtp.cpp): binary legacy, 5.1 with METADATA
// blocks (cut out before VTK reads), XML inline zlib-compressed and appended raw.
TEST(ReadVtk, checkedLayoutsLoadWhole) {
  for (const char* f : {"ok_cube_binary.vtk", "ok_cube_binary.vtp", "ok_cube_appended.vtp"}) {
    const LoadedMesh m = meshlit::read_mesh_file(data(f));
    EXPECT_EQ(m.mesh.n_vertices(), 8u) << f;
    EXPECT_EQ(m.mesh.n_faces(), 6u) << f;
    EXPECT_EQ(boundary_edges(m.mesh), 0u) << f;
    EXPECT_EQ(point(m, 6), Vec3d(1.75, 0.0, 3.75)) << f;
  }
  const LoadedMesh q = meshlit::read_mesh_file(data("ok_quad_v5_metadata.vtk"));
  EXPECT_EQ(q.mesh.n_vertices(), 4u);
  EXPECT_EQ(q.mesh.n_faces(), 1u);
}

// Legacy files as VTK 9.1's vtkPolyDataWriter writes them (both written by it, file versions 4.2
// and 5.1): METADATA blocks after a FIELD array (COMPONENT_NAMES and INFORMATION with a string
// key), after POINTS (INFORMATION with a double vector key) and after NORMALS (COMPONENT_NAMES,
// the last block ending the file). Each block is cut out before VTK reads; what follows it must
// be read whole (a block that swallowed the polygons left "no faces").
TEST(ReadVtk, metadataBlocksAsVtk9WritesThemAreRead) {
  for (const char* f : {"ok_vtk9_metadata.vtk", "ok_vtk9_metadata_v51.vtk"}) {
    const LoadedMesh m = meshlit::read_mesh_file(data(f));
    EXPECT_EQ(m.mesh.n_vertices(), 4u) << f;
    EXPECT_EQ(m.mesh.n_faces(), 1u) << f;
    EXPECT_EQ(point(m, 2), Vec3d(1, 1, 0)) << f;
    EXPECT_EQ(m.file_normals_unusable, "") << f;
    EXPECT_EQ(m.file_corner_normals, std::vector<Vec3d>(4, Vec3d(0, 0, 1))) << f;
  }
}

// An array with only some components named: vtkDataWriter writes an empty line for each
// unnamed one (the file is its own, from VTK 9's Python), and the block ends after them
// (a review: the empty first name was taken for the block's end, and the file refused).
TEST(ReadVtk, componentNamesWithUnnamedComponentsAreRead) {
  for (const char* f :
       {"ok_vtk9_metadata_partial_names.vtk", "ok_vtk9_metadata_partial_names_binary.vtk"}) {
    const LoadedMesh m = meshlit::read_mesh_file(data(f));
    EXPECT_EQ(m.mesh.n_vertices(), 4u) << f;
    EXPECT_EQ(m.mesh.n_faces(), 1u) << f;
    EXPECT_EQ(point(m, 2), Vec3d(1, 1, 0)) << f;
  }
}

TEST(ReadVtk, LegacyTriangleStripBecomesConsistentTriangles) {
  const LoadedMesh m = meshlit::read_mesh_file(data("ok_strip.vtk"));
  EXPECT_EQ(m.format, "vtk");
  ASSERT_EQ(m.mesh.n_vertices(), 6u);
  // POLYGONS 4 0 1 2 3;  TRIANGLE_STRIPS 4 1 4 2 5 -> (1 4 2), (4 5 2): the second triangle's
  // winding flipped back, so both agree with the quad.
  EXPECT_EQ(file_faces(m), (Faces{{0, 1, 2, 3}, {1, 4, 2}, {4, 5, 2}}));
  EXPECT_EQ(m.report.triangle_strips_split, 1u);
  EXPECT_EQ(m.report.faces_in_file, 3u);
  EXPECT_EQ(m.report.faces_split_off, 0u) << joined(m.report.messages);
  EXPECT_EQ(m.report.faces_dropped, 0u);
  EXPECT_TRUE(m.report.changed());
  EXPECT_EQ(m.file_vertex_count, 6u);
}

// ---------------------------------------------------------------- bad input

struct BadCase {
  const char* name;   // the test's name
  const char* file;   // in tests/data (some do not exist, on purpose)
  const char* place;  // InputError::place(), exactly
  const char* cause;  // a piece of InputError::cause() ("": not checked)
};
void PrintTo(const BadCase& c, std::ostream* os) {
  *os << c.file;
}

const BadCase kBad[] = {
    {"MissingFile", "does_not_exist.obj", "", "cannot open"},
    {"MissingVtpFile", "does_not_exist.vtp", "", "cannot open"},
    {"MissingOmFile", "does_not_exist.om", "", "cannot open"},
    {"UnknownExtension", "bad_unknown_extension.xyz", "", "unknown mesh format '.xyz'"},
    {"NoExtension", "no_extension", "", "no file extension"},
    {"EmptyObj", "bad_empty.obj", "", "no faces"},
    {"EmptyStl", "bad_empty.stl", "", "truncated STL"},
    {"ObjWithOnlyVertices", "bad_vertices_only.obj", "", "no faces"},
    {"NanCoordinate", "bad_nan.obj", "line 3", "not a finite number"},
    {"InfiniteCoordinate", "bad_inf.obj", "line 3", "out of the range"},
    {"MalformedNumber", "bad_number.obj", "line 3", "'abc'"},
    {"ObjIndexOutOfRange", "bad_index_range.obj", "line 5", "vertex 9"},
    {"ObjIndexZero", "bad_index_zero.obj", "line 5", "vertex 0"},
    {"ObjRelativeIndexBeforeTheFirstVertex", "bad_index_negative.obj", "line 5", "vertex -4"},
    {"ObjNormalIndexOutOfRange", "bad_normal_index.obj", "line 6", "normal 2"},
    {"OffTruncated", "bad_truncated.off", "line 4", "file ends"},
    {"OffBadHeader", "bad_header.off", "line 1", "not an OFF header"},
    {"OffCountsImpossibleForTheFileSize", "bad_counts.off", "line 2", "cannot fit"},
    {"OffFaceLineEndsEarly", "bad_short_face.off", "line 7", "expected a vertex index"},
    {"PlyWithoutEndHeader", "bad_no_end_header.ply", "line 8", "end_header"},
    {"PlyTruncatedBinaryBody", "bad_truncated_binary.ply", "vertex 5", "truncated"},
    {"PlyTruncatedAsciiBody", "bad_truncated_ascii.ply", "line 11", "truncated"},
    {"PlyUnknownPropertyType", "bad_property_type.ply", "line 4", "'half'"},
    {"PlyFaceIndexOutOfRange", "bad_face_index.ply", "line 14", "vertex 5"},
    {"PlyBinaryFaceIndexOutOfRange", "bad_face_index_binary.ply", "face 1", "vertex 7"},
    // Faces before the vertices are checked against the declared count, and say it (a hunt:
    // "but the file has 0 vertices", with 3 declared).
    {"PlyFacesFirstIndexOutOfRange", "bad_face_index_faces_first.ply", "line 10",
     "vertex 7 but the file has 3 vertices"},
    {"PlyBinaryFacesFirstIndexOutOfRange", "bad_face_index_faces_first_binary.ply", "face 0",
     "vertex 5 but the file has 3 vertices"},
    // The list entry used to be cast to long long before any range check: undefined for NaN.
    {"PlyFaceIndexNan", "bad_face_index_nan.ply", "line 13", "not a usable number"},
    {"ObjPlusMinusSign", "bad_plus_minus.obj", "line 2", "'+-1'"},
    {"OffFractionalIndex", "bad_fractional_index.off", "line 6", "'2.5'"},
    {"PlyFractionalCount", "bad_fractional_count.ply", "line 3", "'3.5'"},
    // A second face element used to be read past, its faces lost without a word.
    {"PlyTwoFaceElements", "bad_two_face_elements.ply", "header", "two 'face' elements"},
    {"StlTriangleCountDisagreesWithSize", "bad_count.stl", "header", "declares 13 triangles"},
    // Its header starts with "solid": it was parsed as ASCII ("unexpected '\x00...' in ASCII
    // STL", or "truncated ASCII STL").
    {"StlBinaryWithSolidHeaderAndWrongCount", "bad_binary_stl_solid_header.stl", "header",
     "neither ASCII STL (no 'facet' after 'solid ...') nor binary STL (84 + 50 x 13 = 734 bytes "
     "for its count of 13 triangles; the file has 684 bytes)"},
    {"StlAsciiTruncatedBeforeEndsolid", "bad_truncated_ascii.stl", "line 11", "endsolid"},
    {"StlFacetWithFourVertices", "bad_four_vertices.stl", "line 7", "more than 3 vertices"},
    {"VtpThatIsNotXml", "bad_not_xml.vtp", "", "VTK could not read"},
    {"VtkThatIsNotPolyData", "bad_not_polydata.vtk", "header", "POLYDATA"},
    {"OmWithoutTheOmMagic", "bad_magic.om", "header", "does not start with 'OM'"},
    {"OmOfAnUnsupportedVersion", "bad_version.om", "header", "version 7.31 is newer than 2.2"},
    // .om files are read by meshlit (om_format.cpp): OpenMesh 9.0 crashed, aborted, ran out of
    // memory or used freed memory on files like these.
    {"OmTruncatedInsideThePositions", "bad_om_truncated_positions.om", "byte 18",
     "needs 192 bytes but only 124 are left"},
    {"OmVertexCountBeyondTheFileSize", "bad_om_huge_vertex_count.om", "header",
     "declares 2147483647 vertices"},
    {"OmChunkRunningPastTheEnd", "bad_om_chunk_past_end.om", "byte 316",
     "needs 1073741824 bytes but only 2 are left"},
    {"OmChunkOfAnUnknownEntity", "bad_om_unknown_entity.om", "byte 302", "entity 3"},
    {"OmFaceHalfedgeOutOfRange", "bad_om_face_halfedge_range.om", "face 2",
     "its halfedge 100 is not one of the file's 24 halfedges"},
    {"OmNextHalfedgeOutOfRange", "bad_om_next_range.om", "halfedge 5", "next halfedge 99"},
    {"OmHalfedgeToVertexOutOfRange", "bad_om_to_vertex_range.om", "halfedge 4", "vertex 50"},
    {"OmFaceCycleThatNeverCloses", "bad_om_open_cycle.om", "face 0", "does not close"},
    {"OmFaceCycleThroughAnotherFace", "bad_om_cycle_other_face.om", "face 0", "borders face 1"},
    {"OmFacesWithoutFaceTopology", "bad_om_no_faces_chunk.om", "", "no face topology"},
    {"OmTwoDimensionalPositions", "bad_om_positions_2d.om", "byte 16", "positions of 2"},
    {"OmNanCoordinate", "bad_om_nan.om", "vertex 3", "not a finite number"},
    {"OmVersion1FaceIndexOutOfRange", "bad_om_v1_index_range.om", "face 4", "vertex 8"},
    // Legacy .vtk, checked before VTK 9.1 sees it (vtk_check_legacy.cpp): it segfaulted on the cell
    // lists, allocated whatever a count said, or took truncated data as read.
    {"VtkLowercaseAsciiTruncatedPolygons", "bad_vtk_lowercase_ascii_truncated.vtk", "line 11",
     "the file ends where POLYGONS value 3 should be"},
    {"VtkWordAmongTheIndices", "bad_vtk_word_among_indices.vtk", "line 10", "found 'one'"},
    {"VtkIndexBeyondInt", "bad_vtk_index_beyond_int.vtk", "line 10", "found '5000000000'"},
    {"VtkPointCountWhoseTripleOverflows", "bad_vtk_points_overflow.vtk", "line 5",
     "3074457345618258603 is more than a file of"},
    {"VtkIndexPastThePoints", "bad_vtk_index_range.vtk", "line 9", "refers to point 7"},
    {"VtkNegativeListSize", "bad_vtk_negative_size.vtk", "line 9", "found '-4'"},
    {"VtkPointDataScalarsShort", "bad_vtk_short_point_data.vtk", "line 15",
     "POINT_DATA SCALARS value 2"},
    {"VtkNormalsShort", "bad_vtk_short_normals.vtk", "line 15", "POINT_DATA NORMALS value 6"},
    {"VtkVersion5LastOffsetNotConnectivitySize", "bad_vtk_v5_last_offset.vtk", "line 10",
     "the last offset is 4 but the connectivity has 3 values"},
    {"VtkBinaryTruncatedPolygons", "bad_vtk_binary_truncated_polygons.vtk", "line 8",
     "POLYGONS needs 120 bytes of binary data but only 38 are left"},
    {"VtkBinaryCellLargerThanTheList", "bad_vtk_binary_cell_too_big.vtk", "line 7",
     "cell 1 has 100 points, more than the list has left"},
    {"VtkBinaryHugeCountOnATinyBody", "bad_vtk_binary_huge_count.vtk", "line 5",
     "1000000000 is more than a file of 347 bytes"},
    // VTK 9.1 keeps the last of two sections of one cell kind: the first one's faces were lost
    // without a word (the file read as one face, exit 0).
    {"VtkSecondPolygonsSection", "bad_vtk_two_polygons_sections.vtk", "line 9",
     "a second POLYGONS section (VTK would keep only the last; the first is at line 7)"},
    {"VtkSecondTriangleStripsSection", "bad_vtk_two_strips_sections.vtk", "line 9",
     "a second TRIANGLE_STRIPS section (VTK would keep only the last; the first is at line 7)"},
    // .vtp: VTK 9.1 read past a short base64 block (faces made up, exit 0) and allocated
    // whatever a count said.
    {"VtpBase64ShorterThanItsHeader", "bad_vtp_short_base64.vtp", "line 12",
     "its header says 96 bytes but the base64 data holds 64"},
    // A compressed block size of 0: VTK divided by it (SIGFPE; the fuzz pass's find).
    {"VtpCompressedBlockSizeZero", "bad_vtp_zero_block_size.vtp", "line 12",
     "its compression header gives a block size of 0"},
    {"VtpBillionPoints", "bad_vtp_huge_point_count.vtp", "line 7",
     "3000000000 values are needed but the array holds 24"},
    {"VtpBillionPolygons", "bad_vtp_huge_polygon_count.vtp", "line 15",
     "1000000000 values are needed but the array holds 6"},
    {"VtpOffsetBeyondTheConnectivity", "bad_vtp_offset_beyond_connectivity.vtp", "line 12",
     "1000000000 values are needed but the array holds 24"},
    {"VtpPointsOfTwoComponents", "bad_vtp_points_two_components.vtp", "line 7",
     "must have NumberOfComponents=\"3\""},
    // Nested 70 deep: VTK 9.1's XML reader recurses over the element tree (150000 levels
    // overflowed its stack); refused before VTK parses it (HostileVtp.deeplyNestedXmlIsRefused).
    {"VtpNestedTooDeep", "bad_vtp_nested_too_deep.vtp", "line 8",
     "XML elements nested more than 64 deep (at byte 609, in <X>)"},
    // FieldData arrays were not checked: VTK sized them by NumberOfTuples (std::bad_alloc with
    // neither file nor place, or "no points: the mesh is empty" for a file with 5 points).
    {"VtpFieldDataBillionTuples", "bad_vtp_fielddata_huge.vtp", "line 3",
     "FieldData F: 1000000000 values are needed but the array holds 1"},
    {"VtpFieldDataShort", "bad_vtp_fielddata_short.vtp", "line 3",
     "FieldData F: 100000000 values are needed but the array holds 1"},
    {"VtpFieldDataHugeComponents", "bad_vtp_fielddata_huge_components.vtp", "line 3",
     "FieldData F: 100000 components"},
    // METADATA blocks: a count that runs past the block took the rest of the file with it (the
    // polygons lost: "no faces: the mesh is empty"); a key without its DATA line was taken.
    {"VtkMetadataInformationCountPastItsKeys", "bad_vtk_metadata_information_count.vtk", "line 10",
     "INFORMATION 1000000000 (line 8): key 0 should be 'NAME name LOCATION location', found "
     "'POLYGONS 1 5'"},
    {"VtkMetadataKeyWithoutData", "bad_vtk_metadata_key_without_data.vtk", "line 10",
     "INFORMATION 1 (line 8): key L2_NORM_RANGE has no DATA line after its NAME line"},
    // A FieldData array of no type, or of one VTK's XML reader does not know, crashed VTK
    // (a review; no type is what VTK's writer gives a vtkVariantArray).
    {"VtpFieldDataArrayWithoutType", "bad_vtp_fielddata_no_type.vtp", "line 4", "has no type"},
    // The same without NumberOfTuples: VTK still makes the array, from no type, and crashed
    // (segfault in vtkXMLReader::ReadXMLInformation; the closing fuzz run of a stop).
    {"VtpFieldDataArrayWithoutTypeOrTuples", "bad_vtp_fielddata_no_type_no_tuples.vtp", "line 4",
     "FieldData var has no type"},
    {"VtpFieldDataArrayOfUnknownType", "bad_vtp_fielddata_unknown_type.vtp", "line 4",
     "is not one of VTK's XML data types"},
    // Points of type String: VTK's reader dropped them and the file read as "no points: the
    // mesh is empty" (a hunt).
    {"VtpPointsOfStrings", "bad_vtp_string_points.vtp", "line 4",
     "the Points array is of type 'String': points must be numbers"},
    // A hunt after the CI's fuzz leak (each file its reproducer). A CellData array VTK could
    // not read, in a piece without PointData: SIGSEGV (VTK's message names the PointData
    // element); an empty PointData is put in for VTK, and its own error is the message.
    {"VtpCellDataNotANumber", "bad_vtp_celldata_not_a_number.vtp", "",
     "VTK could not read it (vtkXMLPolyDataReader: Cannot read cell data array \"c\""},
    // VTK fills a later piece's arrays from the first piece's, by position: a String one from
    // a Float32 one was SIGSEGV; a later piece without the first's normals left them unset.
    {"VtpPiecesStringThenFloat", "bad_vtp_pieces_string_then_float.vtp", "line 16",
     "piece 1's PointData array 0 is 's' (Float32, 1 component) where the first piece's is 's' "
     "(String, 1 component)"},
    {"VtpNormalsOnlyInFirstPiece", "bad_vtp_normals_only_in_first_piece.vtp", "line 16",
     "piece 1's PointData array 0 is missing where the first piece's is 'A' (Float32, 3 components)"},
    // Each of these read with exit 0 and lost what the file says, without a word: indices past
    // the last offset, the normals (IdType: the whole piece, "no points"), the polygons or the
    // normals after a METADATA block that no empty line ends, a second NORMALS.
    {"VtpOffsetsEndBeforeConnectivity", "bad_vtp_offsets_end_before_connectivity.vtp", "line 10",
     "Polys: the last offset is 3 but the connectivity holds 4 indices"},
    {"VtpIdTypeInAPiece", "bad_vtp_idtype_point_data.vtp", "line 13",
     "PointData N: type 'IdType' in a piece, which VTK 9.1's XML reader does not read"},
    {"VtpNormalsOfTwoComponents", "bad_vtp_normals_two_components.vtp", "line 13",
     "the Normals array 'N' has NumberOfComponents=\"2\" (normals have \"3\")"},
    {"VtpNormalsNameNoArray", "bad_vtp_normals_name_no_array.vtp", "line 5",
     "PointData Normals=\"X\" names no array of the piece's PointData"},
    {"VtkMetadataNotEndedBeforePolygons", "bad_vtk_metadata_no_empty_line.vtk", "line 11",
     "METADATA (line 7): 'POLYGONS 2 8' where an empty line should end the block"},
    {"VtkMetadataNotEndedBeforeNormals", "bad_vtk_metadata_no_empty_line_before_normals.vtk", "line 18",
     "METADATA (line 14): 'NORMALS n float' where an empty line should end the block"},
    {"VtkTwoNormals", "bad_vtk_two_normals.vtk", "line 12",
     "a second NORMALS in POINT_DATA (VTK would keep only the first, at line 10)"},
    // A second hunt: a second section of one kind in a piece went unchecked (VTK reads the
    // last, the check read the first: a short base64 block read past, points invented from
    // uninitialised memory, the first Polys replaced); normals named by a later piece only or
    // in a PointData VTK does not read were lost; a PLY element with a property twice or two
    // index lists read one of them.
    {"VtpSecondPolys", "bad_vtp_second_polys.vtp", "line 7",
     "a second <Polys> in one piece (VTK would read only the last; the first is at line 6)"},
    {"VtpSecondPoints", "bad_vtp_second_points.vtp", "line 6",
     "a second <Points> in one piece (VTK would read only the last; the first is at line 5)"},
    {"VtpTwoPointData", "bad_vtp_two_point_data.vtp", "line 7",
     "a second <PointData> in one piece (VTK would read only the last; the first is at line 7)"},
    {"VtpNormalsOnlyInLaterPiece", "bad_vtp_normals_only_in_later_piece.vtp", "line 11",
     "piece 1's PointData names Normals=\"n\" where the first piece's names none"},
    {"PlyTwoIndexLists", "bad_ply_two_index_lists.ply", "header",
     "PLY face element has both a vertex_indices and a vertex_index list"},
    {"PlyPropertyTwice", "bad_ply_property_twice.ply", "line 6",
     "a second property 'x' in element 'vertex'"},
    // A review: a DOCTYPE's entity expanded into a CellData the check never saw (SIGSEGV), a
    // character reference made two values of one word, IdType connectivity.
    {"VtpDoctypeEntity", "bad_vtp_doctype_entity.vtp", "line 2",
     "a DOCTYPE (its entities would be read as markup this check does not see)"},
    {"VtpCharacterReference", "bad_vtp_character_reference.vtp", "line 6",
     "a character or entity reference in an array's data"},
    {"VtpIdTypeConnectivity", "bad_vtp_idtype_connectivity.vtp", "line 8",
     "Polys connectivity: type 'IdType' in a piece"},
    // Strings where VTK wants numbers: it leaked the array and dropped the rest of POINT_DATA
    // without an error (the CI's fuzz pass). More kinds in HostileVtk.stringArrays...
    {"VtkNormalsOfStrings", "bad_vtk_string_normals.vtk", "line 10",
     "POINT_DATA NORMALS: data type 'utf8_string' is not a numeric type"},
    {"VtkMetadataComponentNamesShort", "bad_vtk_metadata_component_names_short.vtk", "line 14",
     "METADATA COMPONENT_NAMES: the file ends after 1 of the array's 3 component names"},
};

class BadInput : public ::testing::TestWithParam<BadCase> {};

TEST_P(BadInput, ThrowsInputErrorNamingFileAndPlace) {
  const BadCase& c = GetParam();
  const std::string path = data(c.file);
  const std::optional<InputError> e = read_error(path);
  ASSERT_TRUE(e.has_value());
  const std::string what = e->what();
  EXPECT_EQ(e->file(), path);
  EXPECT_EQ(e->place(), c.place) << what;
  EXPECT_NE(e->cause().find(c.cause), std::string::npos) << what;
  EXPECT_FALSE(e->cause().empty());
  // what() is "FILE:PLACE: CAUSE", or "FILE: CAUSE" for the file as a whole.
  const std::string place = c.place;
  EXPECT_EQ(what, path + (place.empty() ? "" : ":" + place) + ": " + e->cause());
  EXPECT_EQ(what.find(":line 0:"), std::string::npos) << what;
}

INSTANTIATE_TEST_SUITE_P(Files, BadInput, ::testing::ValuesIn(kBad),
                         [](const ::testing::TestParamInfo<BadCase>& info) {
                           return std::string(info.param.name);
                         });

// ---------------------------------------------------------------- what a path names

// A path that names something else than a regular file, made in a ScratchDir by `make`.
struct SpecialFileCase {
  const char* name;
  const char* file;                                    // its name in the ScratchDir
  void (*make)(const std::string& path);               // makes it
  const char* cause;                                   // InputError::cause(), exactly
};
void PrintTo(const SpecialFileCase& c, std::ostream* os) {
  *os << c.name;
}

void make_fifo(const std::string& path) {
  ASSERT_EQ(::mkfifo(path.c_str(), 0600), 0) << std::strerror(errno);
}
void make_directory(const std::string& path) {
  fs::create_directory(path);
}
void make_link_to_dev_zero(const std::string& path) {
  fs::create_symlink("/dev/zero", path);
}
void make_dangling_link(const std::string& path) {
  fs::create_symlink(path + ".nowhere", path);
}
void make_socket(const std::string& path) {
  const int s = ::socket(AF_UNIX, SOCK_STREAM, 0);
  ASSERT_GE(s, 0) << std::strerror(errno);
  sockaddr_un a{};
  a.sun_family = AF_UNIX;
  ASSERT_LT(path.size(), sizeof a.sun_path) << "a socket's path must be short";
  std::memcpy(a.sun_path, path.c_str(), path.size() + 1);
  EXPECT_EQ(::bind(s, reinterpret_cast<const sockaddr*>(&a), sizeof a), 0) << std::strerror(errno);
  ::close(s);  // the socket file stays
}

// A FIFO was opened and read like a file: opening it waits for a writer, forever. A
// directory on ext4 was "read" (ftell says 2^63 - 1) into basic_string::_M_create.
const SpecialFileCase kSpecialFiles[] = {
    {"fifoObj", "f.obj", make_fifo, "is not a regular file (a FIFO)"},
    {"fifoPly", "f.ply", make_fifo, "is not a regular file (a FIFO)"},
    {"fifoOm", "f.om", make_fifo, "is not a regular file (a FIFO)"},
    {"fifoVtp", "f.vtp", make_fifo, "is not a regular file (a FIFO)"},
    {"fifoVtk", "f.vtk", make_fifo, "is not a regular file (a FIFO)"},
    {"directoryObj", "d.obj", make_directory, "is a directory"},
    {"directoryOm", "d.om", make_directory, "is a directory"},
    {"directoryVtp", "d.vtp", make_directory, "is a directory"},
    {"devZeroThroughALink", "z.stl", make_link_to_dev_zero,
     "is not a regular file (a character device)"},
    {"socket", "s.off", make_socket, "is not a regular file (a socket)"},
    {"danglingLink", "l.obj", make_dangling_link, "cannot open: No such file or directory"},
};

class SpecialFile : public ::testing::TestWithParam<SpecialFileCase> {};

TEST_P(SpecialFile, isAnInputErrorNamingItNeverAHang) {
  const SpecialFileCase& c = GetParam();
  ScratchDir dir;
  const std::string path = dir.file(c.file);
  c.make(path);
  ASSERT_FALSE(HasFatalFailure());
  ::alarm(20);  // a hang ends the test process (SIGALRM) instead of waiting for ctest
  const std::optional<InputError> e = read_error(path);
  ::alarm(0);
  ASSERT_TRUE(e.has_value());
  EXPECT_EQ(e->file(), path);
  EXPECT_EQ(e->place(), "") << e->what();
  EXPECT_EQ(e->cause(), c.cause) << e->what();
}

INSTANTIATE_TEST_SUITE_P(Paths, SpecialFile, ::testing::ValuesIn(kSpecialFiles),
                         [](const ::testing::TestParamInfo<SpecialFileCase>& info) {
                           return std::string(info.param.name);
                         });

TEST(FileLinks, aLinkToARegularFileIsFollowed) {
  ScratchDir dir;
  const std::string link = dir.file("cube.obj");
  fs::create_symlink(data("ok_cube.obj"), link);
  const LoadedMesh m = meshlit::read_mesh_file(link);
  EXPECT_EQ(m.mesh.n_faces(), 6u);
  EXPECT_EQ(m.path, link);
}

// read_file_bytes' limit bounds what it reads: a file at the limit is read, one byte more is
// refused, by its size when fstat knows it and while reading when it does not.
TEST(ReadFileBytes, aFileAtTheLimitIsReadOneByteMoreIsNot) {
  ScratchDir dir;
  const std::string path = dir.file("hundred.obj");
  write_text(path, std::string(100, 'x'));
  EXPECT_EQ(meshlit::read_file_bytes(path, 100), std::string(100, 'x'));
  try {
    (void)meshlit::read_file_bytes(path, 99);
    ADD_FAILURE() << "read past the limit";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), path);
    EXPECT_EQ(e.cause(), "is 100 bytes, more than the 99 bytes meshlit reads for this kind of file");
  }
}

// /proc's files are regular, of size 0 to fstat, and hold more than that: the loop reads
// until the end (not the size fstat gave), and the limit stops it as it reads.
TEST(ReadFileBytes, theLimitHoldsWhileReadingAFileOfUnknownSize) {
  const std::string path = "/proc/self/status";
  struct stat st;
  ASSERT_EQ(::stat(path.c_str(), &st), 0);
  ASSERT_EQ(st.st_size, 0) << "this test needs a file whose size fstat does not know";
  const std::string all = meshlit::read_file_bytes(path);
  EXPECT_NE(all.find("Name:"), std::string::npos) << "read whole, though its size is 0";
  try {
    (void)meshlit::read_file_bytes(path, 64);
    ADD_FAILURE() << "read past the limit";
  } catch (const InputError& e) {
    EXPECT_EQ(e.cause(), "holds more than the 64 bytes meshlit reads for this kind of file");
  }
}

TEST(ReadFileBytes, limitsAreSaidInMiBAndGiB) {
  ScratchDir dir;
  const std::string path = dir.file("big.json");
  write_text(path, std::string((std::size_t(1) << 20) + 1, ' '));
  try {
    (void)meshlit::read_file_bytes(path, std::size_t(1) << 20);
    ADD_FAILURE() << "read past the limit";
  } catch (const InputError& e) {
    EXPECT_EQ(e.cause(), "is 1048577 bytes, more than the 1 MiB meshlit reads for this kind of file");
  }
  EXPECT_EQ(meshlit::kMaxInputFileBytes, std::size_t(2) << 30) << "docs/reliability.md says 2 GiB";
}

// ---------------------------------------------------------------- recoverable faces

struct FixCase {
  const char* file;
  const char* format;
  std::size_t vertices, faces;                                               // in the mesh
  std::size_t faces_in_file, dropped, repeats_fixed, split_off, duplicated;  // the report
  Faces faces_by_file_vertex;              // each kept face, its vertices' file indices
  std::vector<std::uint32_t> file_face;    // the file's index of each kept face
  std::vector<std::string> message_words;  // each in the (one) message
};
void PrintTo(const FixCase& c, std::ostream* os) {
  *os << c.file;
}

const FixCase kFix[] = {
    // f 1 2 2 3 -> the triangle 1 2 3
    {"fix_repeat_consecutive.obj",
     "obj",
     4,
     2,
     2,
     0,
     1,
     0,
     0,
     {{0, 1, 2}, {0, 2, 3}},
     {0, 1},
     {"line 6: face 0", "repeated vertex removed", "4 -> 3"}},
    // f 1 3 4 1 -> the triangle 1 3 4 (the last index repeats the first)
    {"fix_repeat_cyclic.obj",
     "obj",
     4,
     2,
     2,
     0,
     1,
     0,
     0,
     {{0, 1, 2}, {0, 2, 3}},
     {0, 1},
     {"line 7: face 1", "repeated vertex removed", "4 -> 3"}},
    // f 1 2 2 -> 2 distinct vertices: dropped
    {"fix_too_few.obj",
     "obj",
     3,
     1,
     2,
     1,
     0,
     0,
     0,
     {{0, 1, 2}},
     {0},
     {"line 6: face 1", "dropped", "fewer than 3"}},
    // f 1 2 3 2 4 -> vertex 2 twice, not in a row: dropped
    {"fix_vertex_twice.obj",
     "obj",
     5,
     1,
     2,
     1,
     0,
     0,
     0,
     {{0, 2, 3}},
     {1},
     {"line 7: face 0", "dropped", "appears twice"}},
    // a third triangle on the edge 1-2: kept with a copy of OBJ vertex 1 (file index 0);
    // messages count vertices as the OBJ file does, from 1
    {"fix_nonmanifold_edge.obj",
     "obj",
     6,
     3,
     3,
     0,
     0,
     1,
     1,
     {{0, 1, 2}, {1, 0, 3}, {0, 1, 4}},
     {0, 1, 2},
     {"line 10: face 2", "complex", "copy of vertex 1"}},
    // the last face of a closed tetrahedron flipped: kept with copies of file vertices 1, 3
    {"fix_flipped_tetra.obj",
     "obj",
     6,
     4,
     4,
     0,
     0,
     1,
     2,
     {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 3, 2}},
     {0, 1, 2, 3},
     {"line 10: face 3", "complex", "copy of vertex 2, 4"}},
    // the second triangle of a strip flipped: kept with a copy of file vertex 1
    {"fix_flipped_strip.obj",
     "obj",
     5,
     2,
     2,
     0,
     0,
     1,
     1,
     {{0, 1, 2}, {1, 2, 3}},
     {0, 1},
     {"line 8: face 1", "complex", "copy of vertex 2"}},
    // two triangles sharing one vertex: OpenMesh holds that, nothing changes
    {"ok_bowtie.obj", "obj", 5, 2, 2, 0, 0, 0, 0, {{0, 1, 2}, {0, 3, 4}}, {0, 1}, {}},
    // OFF 4 0 1 1 2 -> the triangle 0 1 2
    {"fix_off_repeat.off",
     "off",
     4,
     2,
     2,
     0,
     1,
     0,
     0,
     {{0, 1, 2}, {0, 2, 3}},
     {0, 1},
     {"line 8: face 0", "repeated vertex removed", "4 -> 3"}},
    // an STL triangle with two identical corners: welded into one vertex, dropped
    {"fix_stl_degenerate.stl",
     "stl",
     4,
     2,
     3,
     1,
     0,
     0,
     0,
     {{0, 1, 2}, {0, 2, 3}},
     {0, 1},
     {"line 16: face 2", "dropped", "fewer than 3"}},
};

class Recoverable : public ::testing::TestWithParam<FixCase> {};

TEST_P(Recoverable, LoadsAndReportsExactlyWhatChanged) {
  const FixCase& c = GetParam();
  const LoadedMesh m = meshlit::read_mesh_file(data(c.file));
  const meshlit::LoadReport& r = m.report;
  EXPECT_EQ(m.format, c.format);
  EXPECT_EQ(m.mesh.n_vertices(), c.vertices);
  EXPECT_EQ(m.mesh.n_faces(), c.faces);
  EXPECT_EQ(m.file_vertex_count, c.vertices - c.duplicated);

  EXPECT_EQ(r.faces_in_file, c.faces_in_file);
  EXPECT_EQ(r.faces_dropped, c.dropped);
  EXPECT_EQ(r.faces_with_repeats_fixed, c.repeats_fixed);
  EXPECT_EQ(r.faces_split_off, c.split_off);
  EXPECT_EQ(r.vertices_duplicated, c.duplicated);
  EXPECT_EQ(r.triangle_strips_split, 0u);
  EXPECT_EQ(r.changed(), c.dropped + c.repeats_fixed + c.split_off > 0);
  EXPECT_EQ(r.faces_in_file, m.mesh.n_faces() + r.faces_dropped);

  EXPECT_EQ(file_faces(m), c.faces_by_file_vertex);
  EXPECT_EQ(m.file_face, c.file_face);
  expect_copies_map_back(m);

  // Every change is described, once, naming the line and the face.
  EXPECT_EQ(r.messages.size(), c.dropped + c.repeats_fixed + c.split_off) << joined(r.messages);
  EXPECT_EQ(r.messages_suppressed, 0u);
  if (!r.messages.empty()) {
    for (const std::string& w : c.message_words)
      EXPECT_NE(r.messages[0].find(w), std::string::npos)
          << "'" << w << "' is not in: " << r.messages[0];
  }
}

INSTANTIATE_TEST_SUITE_P(Files, Recoverable, ::testing::ValuesIn(kFix),
                         [](const ::testing::TestParamInfo<FixCase>& info) {
                           return test_name(info.param.file);
                         });

TEST(FileVertex, CopiesForANonManifoldEdgeMapBackToTheFileVertex) {
  const LoadedMesh m = meshlit::read_mesh_file(data("fix_nonmanifold_edge.obj"));
  ASSERT_EQ(m.file_vertex_count, 5u);
  ASSERT_EQ(m.mesh.n_vertices(), 6u);
  ASSERT_EQ(m.file_vertex.size(), 6u);
  EXPECT_EQ(m.file_vertex[5], 0u);
  EXPECT_EQ(point(m, 5), point(m, 0));
  // The third face uses the copy, not the file's vertex 0 ...
  EXPECT_EQ(mesh_faces(m.mesh).at(2), (std::vector<std::uint32_t>{5, 1, 4}));
  // ... and the first two still share the edge 0-1.
  EXPECT_TRUE(m.mesh.find_halfedge(Mesh::VertexHandle(0), Mesh::VertexHandle(1)).is_valid());
  EXPECT_FALSE(m.mesh.is_boundary(
      m.mesh.edge_handle(m.mesh.find_halfedge(Mesh::VertexHandle(0), Mesh::VertexHandle(1)))));
  expect_copies_map_back(m);
}

TEST(Report, MessagesStopAtTheLimitAndCountTheRest) {
  ScratchDir dir;
  const std::size_t bad = meshlit::LoadReport::kMaxMessages + 5;
  std::string text = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
  for (std::size_t i = 0; i < bad; ++i) text += "f 1 2 2\n";
  const std::string path = dir.file("many_bad_faces.obj");
  write_text(path, text);
  const LoadedMesh m = meshlit::read_mesh_file(path);
  EXPECT_EQ(m.mesh.n_faces(), 1u);
  EXPECT_EQ(m.report.faces_dropped, bad);
  EXPECT_EQ(m.report.messages.size(), meshlit::LoadReport::kMaxMessages);
  EXPECT_EQ(m.report.messages_suppressed, 5u);
  ASSERT_FALSE(m.report.messages.empty());
  EXPECT_NE(m.report.messages.front().find("line 5: face 1 dropped"), std::string::npos)
      << m.report.messages.front();
}

// ---------------------------------------------------------------- large polygons

// An OBJ of one polygon: `n` vertices on the unit circle, the face naming them in order,
// each index in `extra` added to the face after the vertex of the same index (1-based); with
// an `extra`, the triangle 1 2 3 follows (the file keeps a face when the polygon is dropped).
std::string circle_obj(std::size_t n, const std::vector<std::size_t>& extra = {}) {
  std::string s;
  s.reserve(n * 48);
  char buf[96];
  for (std::size_t i = 0; i < n; ++i) {
    const double a = 2 * 3.14159265358979323846 * double(i) / double(n);
    std::snprintf(buf, sizeof buf, "v %.17g %.17g 0\n", std::cos(a), std::sin(a));
    s += buf;
  }
  s += "f";
  for (std::size_t i = 1; i <= n; ++i) {
    s += " " + std::to_string(i);
    for (std::size_t e : extra)
      if (e == i) s += " " + std::to_string(n / 2);
  }
  return s + (extra.empty() ? "\n" : "\nf 1 2 3\n");
}

// The builder's duplicate-vertex check compared every pair of a face's corners: a polygon of
// 200k vertices took 7 s to load, 1M took 3 minutes. Linear now, each loads in well under a
// second. Nothing here is timed: LargeInput.* runs under a ctest TIMEOUT of 20 s, which the
// 1M polygon exceeds by far if the check is ever quadratic again (200k alone would not).
void expect_one_polygon_loads(std::size_t n) {
  const LoadedMesh m = meshlit::read_mesh_bytes(circle_obj(n), "obj", "circle.obj");
  ASSERT_EQ(m.mesh.n_faces(), 1u);
  EXPECT_EQ(m.mesh.valence(Mesh::FaceHandle(0)), n);
  EXPECT_EQ(m.file_vertex_count, n);
  EXPECT_FALSE(m.report.changed()) << joined(m.report.messages);
}

TEST(LargeInput, polygonOf200kVerticesLoads) {
  expect_one_polygon_loads(200'000);
}

TEST(LargeInput, polygonOfAMillionVerticesLoads) {
  expect_one_polygon_loads(1'000'000);
}

// The same polygon naming a vertex twice far apart: dropped, and said, in one pass.
TEST(LargeInput, polygonOf200kVerticesNamingOneTwiceIsDropped) {
  const std::size_t n = 200'000;
  const LoadedMesh m = meshlit::read_mesh_bytes(circle_obj(n, {n - 10}), "obj", "circle.obj");
  ASSERT_EQ(m.mesh.n_faces(), 1u) << "only the triangle";
  EXPECT_EQ(m.report.faces_dropped, 1u);
  ASSERT_EQ(m.report.messages.size(), 1u);
  EXPECT_NE(m.report.messages[0].find("face 0 dropped: vertex " + std::to_string(n / 2) +
                                      " appears twice"),
            std::string::npos)
      << m.report.messages[0];
}

// 60000 closed cones (three triangles each) that share their apex: every cone after the
// first needs its own copy of the apex. Before, each face searched every copy made so far
// for one with room (60 s here); the search now skips the copies whose fans have closed.
TEST(LargeInput, sixtyThousandClosedFansAtOneVertexLoad) {
  const std::size_t cones = 60'000;
  std::string obj = "v 0 0 0\n";
  for (std::size_t k = 0; k < cones; ++k)
    obj += "v " + std::to_string(k) + " 1 0\nv " + std::to_string(k) + " 0 1\nv " +
           std::to_string(k) + " 1 1\n";
  for (std::size_t k = 0; k < cones; ++k) {
    const std::string b = std::to_string(2 + 3 * k), c = std::to_string(3 + 3 * k),
                      d = std::to_string(4 + 3 * k);
    obj += "f 1 " + b + " " + c + "\nf 1 " + c + " " + d + "\nf 1 " + d + " " + b + "\n";
  }
  const LoadedMesh m = meshlit::read_mesh_bytes(obj, "obj", "cones.obj");
  EXPECT_EQ(m.mesh.n_faces(), 3 * cones);
  EXPECT_EQ(m.file_vertex_count, 1 + 3 * cones);
  EXPECT_EQ(m.report.vertices_duplicated, cones - 1) << "one apex copy per cone after the first";
  EXPECT_EQ(m.mesh.n_vertices(), m.file_vertex_count + cones - 1);
}

// A fan of 300000 triangles around one vertex: a clean mesh, built at once
// (meshio/bulk_build.hpp). Its edges were bucketed by their lower vertex, the apex here,
// and each searched the apex's bucket of 600000: now by the end with the smaller fan.
TEST(LargeInput, aFanOf300kTrianglesAroundOneVertexLoads) {
  const int n = 300'000;
  std::vector<std::array<double, 3>> points{{0, 0, 0}};
  std::vector<std::vector<int>> faces;
  for (int i = 0; i <= n; ++i) {
    const double a = 3.0 * i / n;  // radians: an open fan, less than a full turn
    points.push_back({std::cos(a), std::sin(a), 0});
    if (i) faces.push_back({0, i, i + 1});
  }
  const LoadedMesh m = meshlit::mesh_from_polygons(points, faces, "fan");
  EXPECT_EQ(m.mesh.n_faces(), std::size_t(n));
  EXPECT_FALSE(m.report.changed());
  EXPECT_EQ(m.mesh.valence(Mesh::VertexHandle(0)), std::size_t(n + 1));
}

// 300000 triangles on one edge (a fin; a face repeated over and over does the same): the build
// at once searched the edge's bucket of 300000 for each of them before refusing the list (a
// review measured 4.7 s at 100000, about 40 s here); it stops at the edge's third use now, and
// the faces go in one by one, each with its own copies.
TEST(LargeInput, aFinOf300kTrianglesOnOneEdgeLoads) {
  const int n = 300'000;
  std::vector<std::array<double, 3>> points{{0, 0, 0}, {1, 0, 0}};
  std::vector<std::vector<int>> faces;
  for (int i = 0; i < n; ++i) {
    points.push_back({0.5, 1 + 1e-3 * i, 1e-3 * i});
    faces.push_back({0, 1, i + 2});
  }
  const LoadedMesh m = meshlit::mesh_from_polygons(points, faces, "fin");
  EXPECT_EQ(m.mesh.n_faces(), std::size_t(n));
  EXPECT_EQ(m.report.faces_split_off, std::size_t(n - 1)) << "all run 0 -> 1: only the first fits";
}

// Triangles that meet only at one vertex (a bowtie), and a fan given twice: OpenMesh's add_face
// searched the outgoing halfedges of each corner for the face's edges, so every triangle at a
// vertex that k faces share cost O(k). A bowtie of 40000 triangles took 7.8 s to load, 80000
// over 20 s; a fan of 40000 given twice with the same winding 17.9 s (its second turn shares
// one copy of the apex). The faces that the build at once refuses now go in through FaceAdder
// (meshio/face_adder.hpp), which does not walk a vertex's fan to find an edge. Not timed:
// LargeInput.* runs under ctest's TIMEOUT of 20 s, which the old builder hit on both tests here
// (by its scaling they would take minutes); they load in well under a second now.
TEST(LargeInput, aBowtieOf200kTrianglesAtOneVertexLoads) {
  const int n = 200'000;
  std::vector<std::array<double, 3>> points{{0, 0, 0}};
  std::vector<std::vector<int>> faces;
  for (int i = 0; i < n; ++i) {
    const double a = 2 * M_PI * i / n;
    points.push_back({std::cos(a), std::sin(a), 0});
    points.push_back({std::cos(a), std::sin(a), 1});
    faces.push_back({0, 2 * i + 1, 2 * i + 2});
  }
  const LoadedMesh m = meshlit::mesh_from_polygons(points, faces, "bowtie");
  EXPECT_EQ(m.mesh.n_faces(), std::size_t(n));
  EXPECT_FALSE(m.report.changed()) << "OpenMesh takes every triangle on the shared vertex";
  EXPECT_EQ(m.mesh.n_vertices(), std::size_t(2 * n + 1));
  EXPECT_EQ(m.mesh.valence(Mesh::VertexHandle(0)), std::size_t(2 * n));
}

// A fan of 100000 triangles given twice, the second time with the same winding and then
// reversed: every face of the second turn is kept with copies (the same winding: one copy of
// the apex that they all share, and a copy of each rim vertex they would run along; reversed:
// two copies in all), as FaceRules.copiesForRepeatedFansAndABowtieAreTheSame pins down.
TEST(LargeInput, aFanOf100kTrianglesGivenTwiceLoads) {
  const int n = 100'000;
  for (const bool reversed : {false, true}) {
    SCOPED_TRACE(reversed ? "reversed" : "the same winding");
    std::vector<std::array<double, 3>> points{{0, 0, 0}};
    std::vector<std::vector<int>> faces;
    for (int i = 0; i <= n; ++i) {
      const double a = 3.0 * i / n;
      points.push_back({std::cos(a), std::sin(a), 0});
      if (i) faces.push_back({0, i, i + 1});
    }
    for (int i = 0; i < n; ++i)
      faces.push_back(reversed ? std::vector<int>{0, faces[i][2], faces[i][1]} : faces[i]);
    const LoadedMesh m = meshlit::mesh_from_polygons(points, faces, "fans");
    EXPECT_EQ(m.mesh.n_faces(), std::size_t(2 * n));
    EXPECT_EQ(m.report.faces_split_off, std::size_t(n));
    EXPECT_EQ(m.report.vertices_duplicated, reversed ? 2u : std::size_t(n + 1));
  }
}

// The copies made for faces OpenMesh refuses, on small cases, exactly as the loader made them
// when it called OpenMesh's add_face for each face (before FaceAdder): which vertices are copied,
// in which order, which corners name them, what the report says, and that every copy has its
// file vertex's normal (scene-format.md: copies of a vertex share its normal).
TEST(FaceRules, copiesForRepeatedFansAndABowtieAreTheSame) {
  struct Case {
    const char* name;
    std::vector<std::vector<int>> faces;
    std::vector<std::uint32_t> file_vertex, corner_vertex;
    std::size_t split, duplicated;
    std::vector<std::string> copied;  // each split face's "own copy of vertex ..."
  };
  const std::vector<std::vector<int>> fan{{0, 1, 2}, {0, 2, 3}, {0, 3, 4}};
  auto twice = [&](bool reversed) {
    auto f = fan;
    for (const auto& t : fan) f.push_back(reversed ? std::vector<int>{t[0], t[2], t[1]} : t);
    return f;
  };
  const Case cases[] = {
      {"fan twice, the same winding", twice(false), {0, 1, 2, 3, 4, 0, 1, 2, 3},
       {0, 1, 2, 0, 2, 3, 0, 3, 4, 5, 6, 2, 5, 7, 3, 5, 8, 4}, 3, 4, {"0, 1", "0, 2", "0, 3"}},
      {"fan twice, reversed", twice(true), {0, 1, 2, 3, 4, 0, 3},
       {0, 1, 2, 0, 2, 3, 0, 3, 4, 5, 2, 1, 5, 3, 2, 0, 4, 6}, 3, 2, {"0", "0", "3"}},
      {"bowtie", {{0, 1, 2}, {0, 3, 4}, {0, 5, 6}}, {0, 1, 2, 3, 4, 5, 6},
       {0, 1, 2, 0, 3, 4, 0, 5, 6}, 0, 0, {}},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    int vertices = 0;  // those the faces name: 0 .. the highest
    for (const auto& f : c.faces) vertices = std::max(vertices, *std::max_element(f.begin(), f.end()) + 1);
    std::vector<std::array<double, 3>> points;
    for (int v = 0; v < vertices; ++v) points.push_back({std::cos(v), std::sin(v), 0.1 * v});
    const LoadedMesh m = meshlit::mesh_from_polygons(points, c.faces, "fans");
    EXPECT_EQ(m.file_vertex, c.file_vertex);
    EXPECT_EQ(m.corner_vertex, c.corner_vertex);
    EXPECT_EQ(m.report.faces_split_off, c.split);
    EXPECT_EQ(m.report.vertices_duplicated, c.duplicated);
    ASSERT_EQ(m.report.messages.size(), c.copied.size());
    for (std::size_t i = 0; i < c.copied.size(); ++i)
      EXPECT_EQ(m.report.messages[i],
                "face " + std::to_string(3 + i) +
                    " would make a complex (non-manifold or flipped) edge or vertex: kept with its "
                    "own copy of vertex " + c.copied[i]);
    meshlit::Normals<double> n;
    const meshlit::FaceTable table = meshlit::face_table(m);
    meshlit::compute_normals(table, meshlit::NormalOptions{}, n);
    for (std::size_t v = m.file_vertex_count; v < m.mesh.n_vertices(); ++v)
      EXPECT_EQ(n.vertex[v], n.vertex[m.file_vertex[v]]) << "copy " << v;
  }
}

// ASCII and binary STL add each new corner's vertex as they meet it, between faces. A copy
// made for a face OpenMesh refused then took a file vertex's place: a fin (three faces on one
// edge) followed by one more triangle read as 9 vertices, one of them "isolated", where the
// file has 8. Copies are now made once all faces are read, after the file's vertices.
TEST(FaceRules, stlCopiesComeAfterEveryVertexOfTheFile) {
  auto facet = [](const char* a, const char* b, const char* c) {
    return std::string("facet normal 0 0 0\nouter loop\nvertex ") + a + "\nvertex " + b +
           "\nvertex " + c + "\nendloop\nendfacet\n";
  };
  const std::string stl = "solid fin\n" + facet("0 0 0", "1 0 0", "0 1 0") +
                          facet("1 0 0", "0 0 0", "0 -1 0") + facet("0 0 0", "1 0 0", "0 0 1") +
                          facet("5 5 5", "6 5 5", "5 6 5") + "endsolid fin\n";
  const LoadedMesh m = meshlit::read_mesh_bytes(stl, "stl", "fin.stl");
  ASSERT_EQ(m.file_vertex_count, 8u);
  ASSERT_EQ(m.mesh.n_vertices(), 9u);
  EXPECT_EQ(m.file_vertex[8], 0u) << "the copy is of the fin's first vertex";
  for (std::size_t v = 0; v < m.file_vertex_count; ++v)
    EXPECT_FALSE(m.mesh.is_isolated(Mesh::VertexHandle(int(v)))) << "file vertex " << v;
}

// ---------------------------------------------------------------- hostile .vtp

// The standard base64 of `bytes` (padded with '=').
std::string base64(const std::string& bytes) {
  static const char* digits = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  for (std::size_t i = 0; i < bytes.size(); i += 3) {
    std::uint32_t v = 0;
    for (std::size_t k = 0; k < 3; ++k)
      v = v << 8 | (i + k < bytes.size() ? static_cast<unsigned char>(bytes[i + k]) : 0u);
    for (std::size_t k = 0; k < 4; ++k)
      out += k <= bytes.size() - i ? digits[(v >> (18 - 6 * k)) & 63] : '=';
  }
  return out;
}
// A UInt32 block header (little-endian) saying `n` bytes.
std::string u32(std::uint32_t n) {
  std::string s(4, '\0');
  for (int k = 0; k < 4; ++k) s[std::size_t(k)] = char(n >> (8 * k) & 0xff);
  return s;
}
// A .vtp of one piece of one point (its Points array appended at offset 0, on line 5), then
// `rest` (PointData arrays, line 7 on) and the appended data `appended` in `encoding`.
std::string one_point_vtp(const std::string& rest, const std::string& encoding,
                          const std::string& appended) {
  return "<?xml version=\"1.0\"?>\n"
         "<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt32\">\n"
         "<PolyData>\n<Piece NumberOfPoints=\"1\">\n"
         "<Points><DataArray type=\"Float32\" NumberOfComponents=\"3\" format=\"appended\" offset=\"0\"/></Points>\n"
         "<PointData>\n" + rest + "</PointData>\n</Piece>\n</PolyData>\n"
         "<AppendedData encoding=\"" + encoding + "\">_" + appended + "\n</AppendedData>\n</VTKFile>\n";
}
// `k` one-value PointData arrays at offset 0, each on its own line, then one whose offset is
// past the appended data: the check gets through every one of the k, then refuses the file at
// line 7 + k, before VTK reads it.
std::string arrays_then_one_past(std::size_t k) {
  std::string s;
  for (std::size_t i = 0; i < k; ++i)
    s += "<DataArray type=\"Float32\" Name=\"a" + std::to_string(i) + "\" format=\"appended\" offset=\"0\"/>\n";
  return s + "<DataArray type=\"Float32\" Name=\"past\" format=\"appended\" offset=\"999999999\"/>\n";
}
// The file is refused at `place` for `cause`.
void expect_refused_at(const std::string& path, const std::string& place, const std::string& cause) {
  const std::optional<InputError> e = read_error(path);
  ASSERT_TRUE(e.has_value());
  EXPECT_EQ(e->place(), place) << e->what();
  EXPECT_EQ(e->cause(), cause) << e->what();
}
void expect_past_the_appended_data(const std::string& path, std::size_t k) {
  expect_refused_at(path, "line " + std::to_string(7 + k),
                    "PointData past: offset 999999999 is past the appended data");
}

// Each array's block of appended base64 data was decoded from its offset to the end of the
// appended data: K arrays over L bytes cost K x L (1500 over 4 MB: 34 s). 3000 arrays over
// 4 MB, each holding its one value in the same block, are checked in milliseconds now, and
// would take over a minute, far past the TIMEOUT of LargeInput.*, if it came back.
TEST(LargeInput, manyArraysSharingOneBase64BlockAreCheckedOnce) {
  ScratchDir dir;
  const std::size_t k = 3000, l = 4'000'000;
  const std::string path = dir.file("shared_base64.vtp");
  write_text(path, one_point_vtp(arrays_then_one_past(k), "base64", base64(u32(l) + std::string(l, '\0'))));
  expect_past_the_appended_data(path, k);
}

// The same with raw appended data, which was copied whole for each array (2000 arrays over
// 10 MB: 1.5 s); 100000 arrays over 8 MB would take about a minute.
TEST(LargeInput, manyArraysSharingOneRawBlockAreNotCopied) {
  ScratchDir dir;
  const std::size_t k = 100'000, l = 8'000'000;
  const std::string path = dir.file("shared_raw.vtp");
  write_text(path, one_point_vtp(arrays_then_one_past(k), "raw", u32(l) + std::string(l, '\0')));
  expect_past_the_appended_data(path, k);
}

// Each piece looked through every array of the file for its own: pieces x arrays (100000
// pieces of one array each, 10 MB: 38 s). Linear now: the same 100000 pieces, then one that
// is refused (a point but no Points), are checked in a fraction of a second, before VTK reads
// any of them; pieces x arrays again would take over half a minute, past the TIMEOUT.
TEST(LargeInput, manyPiecesAreEachCheckedAgainstTheirOwnArrays) {
  ScratchDir dir;
  const std::size_t n = 100'000;
  std::string s =
      "<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"LittleEndian\">\n"
      "<PolyData>\n";
  for (std::size_t i = 0; i < n; ++i)
    s += "<Piece NumberOfPoints=\"0\"><PointData><DataArray type=\"Float32\" Name=\"x\"></DataArray></PointData></Piece>\n";
  s += "<Piece NumberOfPoints=\"1\"></Piece>\n</PolyData>\n</VTKFile>\n";
  const std::string path = dir.file("pieces.vtp");
  write_text(path, s);
  expect_refused_at(path, "line " + std::to_string(4 + n), "the piece has 1 points but no Points array");
}

// A tag with no '=' in it had its '=' looked for in the rest of the file: 500000 "<a/>" took
// 6 s. 2000000 of them (8 MB) in a piece that is then refused (a point but no Points) are
// scanned in a fraction of a second; quadratic again, they would take over a minute.
TEST(LargeInput, manyTagsWithoutAttributesAreScannedOnce) {
  ScratchDir dir;
  std::string s =
      "<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"LittleEndian\">\n"
      "<PolyData>\n<Piece NumberOfPoints=\"1\">\n";
  for (std::size_t i = 0; i < 2'000'000; ++i) s += "<a/>";
  s += "\n</Piece>\n</PolyData>\n</VTKFile>\n";
  const std::string path = dir.file("tags.vtp");
  write_text(path, s);
  expect_refused_at(path, "line 4", "the piece has 1 points but no Points array");
}

// What an appended base64 block holds, now counted instead of decoded: up to the first
// character that is not base64 ('=' padding, '<', a space, which VTK's stream does not skip in
// appended data), 3 bytes a whole quad and 1 or 2 for a padded one. The Points array needs 12
// bytes; each block's header says `says`.
TEST(HostileVtp, appendedBase64BlockHoldsWhatItsCharactersDecodeTo) {
  struct Case {
    std::uint32_t says;
    std::string data;  // after the header, before encoding
    std::string cause;  // "" : the check passes (and the mesh of one point has no faces)
    std::size_t space_at = std::string::npos;  // a space put into the encoded text here
  };
  const std::string bytes12(12, '\x01');
  const Case cases[] = {
      {12, bytes12, ""},
      {13, bytes12, "Points: its header says 13 bytes but the base64 data holds 12"},  // "==" after 12
      {14, bytes12.substr(0, 11), "Points: its header says 14 bytes but the base64 data holds 11"},  // no padding
      {14, bytes12.substr(0, 10), "Points: its header says 14 bytes but the base64 data holds 10"},  // "="
      {14, bytes12.substr(0, 9), "Points: its header says 14 bytes but the base64 data holds 9"},  // "=="
      {12, bytes12, "Points: its header says 12 bytes but the base64 data holds 5", 12},
      {12, bytes12, "Points: its header needs 4 bytes", 2},
  };
  ScratchDir dir;
  for (const Case& c : cases) {
    std::string text = base64(u32(c.says) + c.data);
    if (c.space_at != std::string::npos) text.insert(c.space_at, " ");
    const std::string path = dir.file("block.vtp");
    write_text(path, one_point_vtp("", "base64", text));
    const std::optional<InputError> e = read_error(path);
    ASSERT_TRUE(e.has_value()) << text;
    if (c.cause.empty()) {
      EXPECT_EQ(e->cause(), "no faces: the mesh is empty") << text << ": " << e->what();
    } else {
      EXPECT_EQ(e->place(), "line 5") << text << ": " << e->what();
      EXPECT_EQ(e->cause(), c.cause) << text << ": " << e->what();
    }
  }
}

// ---------------------------------------------------------------- hostile .om

// A version 1.0 'T' .om file: 3 vertices, then `faces` triangles of one-byte indices (0 0 0).
std::string om_v1_triangles(std::uint32_t declared, std::size_t faces) {
  std::string s = "OMT";
  s += char(1 << 5);  // version 1.0
  for (std::uint32_t v : {3u, declared, 0u}) s += u32(v);
  s += '\0';
  s += char((1 << 10 | 2 << 11) >> 8);  // vertex positions: 3 floats (chunk header 0x1400)
  for (int k = 0; k < 9; ++k) s += u32(k == 3 || k == 7 ? 0x3f800000u : 0u);  // 0 0 0, 1 0 0, 0 1 0
  s += char(2 << 2 | 7 << 5);  // face topology, 8-bit indices (chunk header 0x00e8)
  s += '\0';
  return s + std::string(3 * faces, '\0');
}

std::size_t peak_rss_bytes() {
  struct rusage u {};
  ::getrusage(RUSAGE_SELF, &u);
  return std::size_t(u.ru_maxrss) * 1024;
}

// A 1.x file's faces were each read into a vector of their own before the memory check: a
// 60 MB file of 20M one-byte-index faces took 1.17 GB (19.5 times the file) before its error.
// They are read again from the file when the faces are built now, after the check. 1M faces
// (3 MB) raise the peak by little more than the file read (by 56 MB before).
TEST(HostileOm, version1FacesTakeNoMemoryOfTheirOwn) {
#if defined(__SANITIZE_ADDRESS__)
  GTEST_SKIP() << "the sanitizer's allocator changes what the peak measures";
#endif
  ScratchDir dir;
  const std::size_t n = 1'000'000;
  const std::string path = dir.file("faces.om");
  {
    const std::string bytes = om_v1_triangles(std::uint32_t(n), n);
    write_text(path, bytes);
  }
  const std::size_t before = peak_rss_bytes();
  const std::optional<InputError> e = read_error(path);  // every face names vertex 0 thrice
  ASSERT_TRUE(e.has_value());
  EXPECT_EQ(e->cause(), "no usable face among the file's 1000000") << e->what();
  const std::size_t rose = peak_rss_bytes() - before;
  EXPECT_LT(rose, 5 * 3 * n) << "the peak rose by " << rose << " bytes, more than 5 times the file";
}

// A face count the bytes cannot hold is refused at the header, before anything is allocated.
TEST(HostileOm, version1FaceCountBeyondTheBytesIsRefusedAtTheHeader) {
  ScratchDir dir;
  const std::string path = dir.file("count.om");
  write_text(path, om_v1_triangles(1'000'000'000u, 2));
  const std::optional<InputError> e = read_error(path);
  ASSERT_TRUE(e.has_value());
  EXPECT_EQ(e->what(), path + ":header: declares 1000000000 faces, which need at least "
                              "3000000000 bytes, but the file has 46 after its header");
}

// A valid .vtp of one triangle, `extra` nested <X> elements after its Piece (the deepest at
// depth 2 + extra), all on line 8.
std::string nested_vtp(std::size_t extra) {
  std::string x;
  x.reserve(7 * extra);
  for (std::size_t i = 0; i < extra; ++i) x += "<X>";
  for (std::size_t i = 0; i < extra; ++i) x += "</X>";
  return "<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
         "<PolyData>\n<Piece NumberOfPoints=\"3\" NumberOfPolys=\"1\">\n"
         "<Points><DataArray type=\"Float32\" NumberOfComponents=\"3\" format=\"ascii\">0 0 0 1 0 0 0 1 0</DataArray></Points>\n"
         "<Polys><DataArray type=\"Int32\" Name=\"connectivity\" format=\"ascii\">0 1 2</DataArray>"
         "<DataArray type=\"Int32\" Name=\"offsets\" format=\"ascii\">3</DataArray></Polys>\n</Piece>\n" +
         x + "\n</PolyData>\n</VTKFile>\n";
}

// VTK 9.1's XML reader recurses over the element tree: 150000 nested elements in a valid .vtp
// overflowed its stack (SIGSEGV), 100000 took 282 MB. The pre-check (one pass, a stack of
// names, no recursion) refuses an element deeper than 64 before VTK parses the file; 64 levels
// still load. A million levels are refused at the 65th, in linear time and little memory.
TEST(HostileVtp, deeplyNestedXmlIsRefused) {
#if defined(__SANITIZE_ADDRESS__)
  const bool measure_peak = false;
#else
  const bool measure_peak = true;
#endif
  struct Case {
    const char* name;
    std::size_t extra;  // nested <X> after the Piece: the deepest element is at 2 + extra
    bool refused;
  };
  const Case cases[] = {
      {"sixtyFourLevelsLoad", 62, false},
      {"sixtyFiveLevelsAreRefused", 63, true},
      {"stackOverflowingDepthIsRefused", 150'000, true},
      {"aMillionLevelsAreRefused", 1'000'000, true},
  };
  ScratchDir dir;
  const std::size_t at = nested_vtp(0).find("\n</PolyData>") + 3 * 62;  // the 63rd <X>
  for (const Case& c : cases) {
    const std::string path = dir.file(std::string(c.name) + ".vtp");
    write_text(path, nested_vtp(c.extra));
    if (!c.refused) {
      const LoadedMesh m = meshlit::read_mesh_file(path);
      EXPECT_EQ(m.mesh.n_faces(), 1u) << c.name;
      continue;
    }
    const std::size_t before = peak_rss_bytes();
    const auto t0 = std::chrono::steady_clock::now();
    const std::optional<InputError> e = read_error(path);
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    ASSERT_TRUE(e.has_value()) << c.name;
    EXPECT_EQ(e->place(), "line 8") << c.name;
    EXPECT_EQ(e->cause(), "XML elements nested more than 64 deep (at byte " + std::to_string(at) +
                              ", in <X>)") << c.name;
    EXPECT_LT(s, 2.0) << c.name;
    if (measure_peak) {
      const std::size_t rose = peak_rss_bytes() - before;
      EXPECT_LT(rose, std::size_t(64) << 20) << c.name << ": the peak rose by " << rose << " bytes";
    }
  }
}

// A .vtp of one triangle with one FieldData array "F" of Float32 declaring `tuples` tuples,
// its data `inline_data` (format `format`) or appended (`appended`, raw).
std::string fielddata_vtp(const std::string& tuples, const std::string& format,
                          const std::string& inline_data, const std::string& appended,
                          const std::string& root_extra = "") {
  return "<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"LittleEndian\" "
         "header_type=\"UInt32\"" + root_extra + ">\n<PolyData>\n"
         "<FieldData><DataArray type=\"Float32\" Name=\"F\" NumberOfTuples=\"" + tuples + "\" format=\"" + format +
         "\"" + (format == "appended" ? " offset=\"0\"/>" : ">" + inline_data + "</DataArray>") +
         "</FieldData>\n<Piece NumberOfPoints=\"3\" NumberOfPolys=\"1\">\n"
         "<Points><DataArray type=\"Float32\" NumberOfComponents=\"3\" format=\"ascii\">0 0 0 1 0 0 0 1 0</DataArray></Points>\n"
         "<Polys><DataArray type=\"Int32\" Name=\"connectivity\" format=\"ascii\">0 1 2</DataArray>"
         "<DataArray type=\"Int32\" Name=\"offsets\" format=\"ascii\">3</DataArray></Polys>\n</Piece>\n</PolyData>\n" +
         (format == "appended" ? "<AppendedData encoding=\"raw\">_" + appended + "\n</AppendedData>\n" : std::string()) +
         "</VTKFile>\n";
}

// The pre-check looked only at the arrays a Piece sizes (Points, Polys, PointData...): a
// FieldData array, which VTK sizes by its NumberOfTuples, ended in std::bad_alloc for 10^9
// tuples (exit 1, no file or place) or in "no points: the mesh is empty" for 10^8. Every array
// is held to its bytes now, in each encoding: one value's data is there, a thousand are asked.
TEST(HostileVtp, fieldDataArrayLongerThanItsBytesIsRefused) {
  const std::string one_float = std::string("\0\0\x80\x3f", 4);
  std::string zheader;  // 1 block of 4 bytes (last 4), compressed to 12: the bytes are not read
  for (std::uint32_t w : {1u, 4u, 4u, 12u}) zheader += u32(w);
  struct Case {
    const char* name;
    std::string text;
    std::string cause;
  };
  const std::string short_cause = "FieldData F: 1000 values are needed but the array holds 1";
  const Case cases[] = {
      {"ascii", fielddata_vtp("1000", "ascii", "1", ""), short_cause},
      {"inlineBase64", fielddata_vtp("1000", "binary", base64(u32(4) + one_float), ""), short_cause},
      {"appendedRaw", fielddata_vtp("1000", "appended", "", u32(4) + one_float), short_cause},
      {"inlineCompressed",
       fielddata_vtp("1000", "binary", base64(zheader) + base64(std::string(12, '\x01')), "",
                     " compressor=\"vtkZLibDataCompressor\""),
       short_cause},
      {"billionTuples", fielddata_vtp("1000000000", "ascii", "1", ""),
       "FieldData F: 1000000000 values are needed but the array holds 1"},
      {"tuplesBeyondInt", fielddata_vtp("3000000000", "ascii", "1", ""),
       "FieldData F: NumberOfTuples 3000000000 is more than the 2147483647 VTK's reader takes"},
      {"tuplesNotANumber", fielddata_vtp("1e9", "ascii", "1", ""),
       "FieldData F NumberOfTuples '1e9' is not a whole number"},
  };
  ScratchDir dir;
  for (const Case& c : cases) {
    const std::string path = dir.file(std::string(c.name) + ".vtp");
    write_text(path, c.text);
    const std::optional<InputError> e = read_error(path);
    ASSERT_TRUE(e.has_value()) << c.name;
    EXPECT_EQ(e->place(), "line 4") << c.name;
    EXPECT_EQ(e->cause(), c.cause) << c.name;
  }
  // The same array with its one value declared loads.
  const std::string path = dir.file("one.vtp");
  write_text(path, fielddata_vtp("1", "appended", "", u32(4) + one_float));
  EXPECT_EQ(meshlit::read_mesh_file(path).mesh.n_faces(), 1u);
}

// A zlib stream of `bytes` in one stored (uncompressed) deflate block, as inflate reads it.
std::string zlib_stored(const std::string& bytes) {
  std::string z = "\x78\x01\x01";
  const std::uint16_t n = std::uint16_t(bytes.size());
  z += char(n & 0xff), z += char(n >> 8), z += char(~n & 0xff), z += char((~n >> 8) & 0xff);
  z += bytes;
  std::uint32_t a = 1, b = 0;
  for (const char c : bytes) a = (a + static_cast<unsigned char>(c)) % 65521, b = (b + a) % 65521;
  const std::uint32_t adler = b << 16 | a;
  for (int k = 3; k >= 0; --k) z += char(adler >> (8 * k) & 0xff);
  return z;
}

// String arrays with their count of strings, in FieldData, PointData and CellData (ASCII and
// base64): read past. A fuzz seed for them too (scripts/fuzz.sh takes tests/data/*.vtp).
TEST(ReadVtk, stringArraysOfTheirOwnCountAreReadPast) {
  const LoadedMesh m = meshlit::read_mesh_file(data("ok_vtp_string_arrays.vtp"));
  EXPECT_EQ(m.mesh.n_faces(), 1u);
  EXPECT_EQ(point(m, 1), Vec3d(1, 0, 0));
}

// A piece with CellData and no PointData reads as it is (VTK is given an empty PointData for
// it, which must change nothing): its two faces and points.
TEST(ReadVtk, cellDataWithoutPointDataReads) {
  const LoadedMesh m = meshlit::read_mesh_file(data("ok_vtp_cell_data_only.vtp"));
  EXPECT_EQ(m.mesh.n_faces(), 2u);
  EXPECT_EQ(point(m, 3), Vec3d(1, 1, 0));
}

// VTK 9.1 splits a String array at its 0 bytes and crashed (SIGSEGV in vtkXMLDataReader::
// ReadPieceData, vtkXMLReader::ReadArrayValues for FieldData) on any count of strings but the
// array's own (a hunt after the CI's fuzz pass; FieldData's "more" by a review). Each case runs in a child, so that a crash is a
// failure of its own rather than the end of the test binary.
TEST(HostileVtpDeathTest, stringArraysMustHoldTheirCountOfStrings) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  struct Case {
    const char* name;
    std::string section, tuples, format, strings;  // strings: the array's bytes
    const char* cause;  // empty: the file reads
  };
  const Case cases[] = {
      {"pointDataAsciiShort", "PointData", "", "ascii", std::string("a\0b\0", 4),
       "PointData s: 3 strings are needed but the array has 2 (each ends with a 0 byte)"},
      {"pointDataBase64Short", "PointData", "", "binary", std::string("a\0b\0c", 5),
       "PointData s: 3 strings are needed but the array has 2 (each ends with a 0 byte)"},
      {"cellDataAppendedOver", "CellData", "", "appended", std::string("a\0b\0", 4),
       "CellData s: 1 string is needed but the array has 2 (each ends with a 0 byte)"},
      {"pointDataCompressedOver", "PointData", "", "zlib", std::string("a\0b\0c\0d\0", 8),
       "PointData s: 3 strings are needed but the array has 4 (each ends with a 0 byte)"},
      {"fieldDataShort", "FieldData", "3", "ascii", std::string("a\0b\0", 4),
       "FieldData s: 3 strings are needed but the array has 2 (each ends with a 0 byte)"},
      {"asciiCodeVtkReadsAsZero", "PointData", "", "ascii", "",
       "PointData s: '256' is not a character code (-128 to 255) of a String array"},
      {"pointDataExact", "PointData", "", "zlib", std::string("a\0b\0c\0", 6), ""},
      {"pointDataUnendedTail", "PointData", "", "appended", std::string("a\0b\0c\0d", 7), ""},
      {"cellDataExactAscii", "CellData", "", "ascii", std::string("\xe2\x82\xac\0", 4), ""},
      // At the PolyData's level, where VTK's writer puts it and its reader reads it (a review:
      // more strings crashed there; inside a piece VTK reads none of it).
      {"fieldDataMore", "FieldData", "2", "binary", std::string("a\0b\0c\0", 6),
       "FieldData s: 2 strings are needed but the array has 3 (each ends with a 0 byte)"},
      {"fieldDataExact", "FieldData", "2", "zlib", std::string("a\0b\0", 4), ""},
  };
  ScratchDir dir;
  for (const Case& c : cases) {
    std::string data, appended;
    if (c.format == "ascii") {
      for (const char ch : c.strings) data += std::to_string(int(static_cast<signed char>(ch))) + " ";
      if (c.strings.empty()) data = "97 0 98 0 99 256";
    } else if (c.format == "binary") {
      data = base64(u32(std::uint32_t(c.strings.size())) + c.strings);
    } else if (c.format == "zlib") {  // one block: count, block size, last block size, its size
      const std::string z = zlib_stored(c.strings);
      const std::uint32_t n = std::uint32_t(c.strings.size());
      data = base64(u32(1) + u32(n) + u32(n) + u32(std::uint32_t(z.size()))) + base64(z);
    } else {
      appended = u32(std::uint32_t(c.strings.size())) + c.strings;
    }
    const std::string format = c.format == "zlib" ? "binary" : c.format;
    const std::string array =
        "<DataArray type=\"String\" Name=\"s\"" +
        (c.tuples.empty() ? std::string() : " NumberOfTuples=\"" + c.tuples + "\"") +
        " format=\"" + format + "\"" +
        (format == "appended" ? std::string(" offset=\"0\"/>") : ">" + data + "</DataArray>");
    const std::string text =
        "<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"LittleEndian\" "
        "header_type=\"UInt32\"" +
        std::string(c.format == "zlib" ? " compressor=\"vtkZLibDataCompressor\"" : "") +
        ">\n<PolyData>\n" + (c.section == "FieldData" ? "<FieldData>" + array + "</FieldData>\n" : std::string()) +
        "<Piece NumberOfPoints=\"3\" NumberOfPolys=\"1\">\n" +
        (c.section == "FieldData" ? std::string() : "<" + c.section + ">" + array + "</" + c.section + ">\n") +
        "<Points><DataArray type=\"Float32\" NumberOfComponents=\"3\" format=\"ascii\">0 0 0 1 0 0 0 1 0</DataArray></Points>\n"
        "<Polys><DataArray type=\"Int32\" Name=\"connectivity\" format=\"ascii\">0 1 2</DataArray>"
        "<DataArray type=\"Int32\" Name=\"offsets\" format=\"ascii\">3</DataArray></Polys>\n</Piece>\n</PolyData>\n" +
        (appended.empty() ? std::string() : "<AppendedData encoding=\"raw\">_" + appended + "\n</AppendedData>\n") +
        "</VTKFile>\n";
    const std::string path = dir.file(std::string(c.name) + ".vtp");
    write_text(path, text);
    const std::string want = c.cause;
    // Exit 0: the expected outcome; 1: read without an error (or with the wrong one, printed);
    // 2: something other than an InputError; a signal: VTK crashed.
    auto child = [&] {
      int code = 1;
      try {
        const LoadedMesh m = meshlit::read_mesh_file(path);
        code = want.empty() && m.mesh.n_faces() == 1 ? 0 : 1;
      } catch (const InputError& e) {
        code = e.place() == (c.section == "FieldData" ? "line 4" : "line 5") && e.cause() == want ? 0 : 1;
        if (code) std::fprintf(stderr, "%s\n", e.what());
      } catch (...) {
        code = 2;
      }
      std::_Exit(code);
    };
    EXPECT_EXIT(child(), ::testing::ExitedWithCode(0), "") << c.name;
  }
}

// A .vtp of one triangle whose offsets array is zlib-compressed (UInt64 headers): one block
// said to be `block` bytes, made of `compressed` bytes of 0x01, which are no zlib stream.
std::string compressed_offsets_vtp(std::uint64_t block, std::size_t compressed) {
  std::string header;
  for (std::uint64_t w : {std::uint64_t(1), block, block, std::uint64_t(compressed)})
    for (int k = 0; k < 8; ++k) header += char(w >> (8 * k) & 0xff);
  return "<?xml version=\"1.0\"?>\n"
         "<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\" "
         "compressor=\"vtkZLibDataCompressor\">\n<PolyData>\n<Piece NumberOfPoints=\"3\" NumberOfPolys=\"1\">\n"
         "<Points><DataArray type=\"Float32\" NumberOfComponents=\"3\" format=\"ascii\">0 0 0 1 0 0 0 1 0</DataArray></Points>\n"
         "<Polys><DataArray type=\"Int32\" Name=\"connectivity\" format=\"ascii\">0 1 2</DataArray>\n"
         "<DataArray type=\"Int32\" Name=\"offsets\" format=\"binary\">" +
         base64(header) + base64(std::string(compressed, '\x01')) +
         "</DataArray></Polys>\n</Piece>\n</PolyData>\n</VTKFile>\n";
}

// The pre-check made a zero-filled buffer of the block size the header claims before it
// decompressed a byte, to read 4: an 8 MB file claiming 6e9-byte blocks took 5.96 GB, a 12 MB
// one ended in std::bad_alloc, with no file or place. A claim of 400 MB (within zlib's 1032
// to 1 of the 400 kB given) is refused at its first bytes now, the peak barely moved.
TEST(HostileVtp, compressedBlockSizeIsNotAllocatedFromTheHeader) {
#if defined(__SANITIZE_ADDRESS__)
  GTEST_SKIP() << "the sanitizer's allocator changes what the peak measures";
#endif
  ScratchDir dir;
  const std::string path = dir.file("z.vtp");
  write_text(path, compressed_offsets_vtp(400'000'000, 400'000));
  const std::size_t before = peak_rss_bytes();
  expect_refused_at(path, "line 7",
                    "Polys offsets: compressed block 0 does not decompress to its 400000000 bytes");
  const std::size_t rose = peak_rss_bytes() - before;
  EXPECT_LT(rose, std::size_t(64) << 20) << "the peak rose by " << rose << " bytes";
}

// An ASCII cell list's values were put in a vector of the declared count before one was read:
// memory 9 times the file, and a 1 GB file ended in std::bad_alloc with neither file nor place.
// A count the bytes left cannot hold (a value takes a digit and a separator) is refused at once.
TEST(HostileVtk, asciiListLongerThanTheBytesLeftIsRefusedBeforeReading) {
  struct Case {
    const char* name;
    std::string text;  // before 4 MB of spaces
    std::string cause;
  };
  const std::string head =
      "# vtk DataFile Version 3.0\nx\nASCII\nDATASET POLYDATA\nPOINTS 3 float\n0 0 0 1 0 0 0 1 0\n";
  const std::string head5 =
      "# vtk DataFile Version 5.1\nx\nASCII\nDATASET POLYDATA\nPOINTS 3 float\n0 0 0 1 0 0 0 1 0\n";
  const std::size_t pad = 4'000'000;
  const Case cases[] = {
      {"legacyList", head + "POLYGONS 1 3000000\n3 0 1 2",
       "POLYGONS's list size 3000000 is more values than the " + std::to_string(pad + 8) +
           " bytes left can hold"},
      {"version5Offsets", head5 + "POLYGONS 3000000 3\nOFFSETS vtktypeint64\n0 3",
       "POLYGONS OFFSETS: 3000000 values are more than the " + std::to_string(pad + 4) +
           " bytes left can hold"},
      {"version5Connectivity",
       head5 + "POLYGONS 2 3000000\nOFFSETS vtktypeint64\n0 3000000\nCONNECTIVITY vtktypeint64\n0 1 2",
       "POLYGONS CONNECTIVITY: 3000000 values are more than the " + std::to_string(pad + 6) +
           " bytes left can hold"},
  };
  ScratchDir dir;
  for (const Case& c : cases) {
    const std::string path = dir.file("list.vtk");
    write_text(path, c.text + std::string(pad, ' '));
    const std::optional<InputError> e = read_error(path);
    ASSERT_TRUE(e.has_value()) << c.name;
    EXPECT_EQ(e->cause(), c.cause) << c.name << ": " << e->what();
    EXPECT_NE(e->place(), "") << c.name;
  }
}

// A string array where VTK 9.1 wants a vtkDataArray (SCALARS, VECTORS, NORMALS, TENSORS,
// TEXTURE_COORDINATES): VTK leaked it and stopped reading the section without an error, so the
// file read as a mesh and the NORMALS after it were lost (the CI's fuzz pass, a leak in
// vtkUnicodeStringArray). A bit array is a vtkDataArray and still reads.
TEST(HostileVtk, stringArraysWhereVtkWantsNumbersAreRefused) {
  struct Case {
    const char* name;
    std::string section;  // after POINT_DATA 3
    const char* cause;    // empty: the file reads, with its normals
  };
  const std::string strings9 = "a\nb\nc\nd\ne\nf\ng\nh\ni\n";
  const Case cases[] = {
      {"scalarsOfStrings", "SCALARS s string 1\nLOOKUP_TABLE default\na\nb\nc\n",
       "POINT_DATA SCALARS: data type 'string' is not a numeric type"},
      {"vectorsOfUtf8Strings", "VECTORS v utf8_string\n" + strings9,
       "POINT_DATA VECTORS: data type 'utf8_string' is not a numeric type"},
      {"normalsOfStrings", "NORMALS m string\n" + strings9,
       "POINT_DATA NORMALS: data type 'string' is not a numeric type"},
      {"tensorsOfUtf8Strings", "TENSORS t utf8_string\n" + strings9 + strings9 + strings9,
       "POINT_DATA TENSORS: data type 'utf8_string' is not a numeric type"},
      {"textureCoordinatesOfStrings", "TEXTURE_COORDINATES t 2 string\na\nb\nc\nd\ne\nf\n",
       "POINT_DATA TEXTURE_COORDINATES: data type 'string' is not a numeric type"},
      {"scalarsOfBits", "SCALARS s bit 1\nLOOKUP_TABLE default\n0 1 1\n", ""},
      {"pedigreeIdsOfStrings", "PEDIGREE_IDS p string\na\nb\nc\n", ""},
  };
  const std::string head =
      "# vtk DataFile Version 3.0\nx\nASCII\nDATASET POLYDATA\nPOINTS 3 float\n0 0 0 1 0 0 0 1 0\n"
      "POLYGONS 1 4\n3 0 1 2\nPOINT_DATA 3\n";
  const std::string normals = "NORMALS n float\n0 0 -1 0 0 -1 0 0 -1\n";
  ScratchDir dir;
  for (const Case& c : cases) {
    const std::string path = dir.file("strings.vtk");
    write_text(path, head + c.section + normals);
    if (*c.cause == '\0') {
      const LoadedMesh m = meshlit::read_mesh_file(path);
      EXPECT_EQ(m.file_corner_normals, std::vector<Vec3d>(3, Vec3d(0, 0, -1))) << c.name;
      continue;
    }
    const std::optional<InputError> e = read_error(path);
    ASSERT_TRUE(e.has_value()) << c.name;
    EXPECT_EQ(e->cause(), c.cause) << c.name << ": " << e->what();
    EXPECT_EQ(e->place(), "line 10") << c.name;  // the line of the type
  }
}

// What follows the declared counts is not read, and the report says so (a hunt: OFF and PLY
// dropped a second face line without a word, where binary STL already noted its extra bytes);
// an OBJ face with normals at some corners drops the file's normals as such, not as "none".
TEST(TrailingContent, linesAndBytesAfterTheDeclaredCountsAreNoted) {
  const std::string off = "OFF\n4 1 0\n0 0 0\n1 0 0\n0 1 0\n1 1 0\n3 0 1 2\n3 1 3 2\n";
  const LoadedMesh m_off = meshlit::read_mesh_bytes(off, "off", "extra.off");
  EXPECT_EQ(m_off.mesh.n_faces(), 1u);
  EXPECT_NE(joined(m_off.report.messages).find("1 line after the 1 declared face not read (from line 8)"),
            std::string::npos) << joined(m_off.report.messages);
  const std::string head = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                           "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n";
  const LoadedMesh m_ply = meshlit::read_mesh_bytes(head + "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n3 0 2 1\n\n3 1 2 0\n",
                                                    "ply", "extra.ply");
  EXPECT_NE(joined(m_ply.report.messages).find("2 lines after the header's elements not read (from line 14)"),
            std::string::npos) << joined(m_ply.report.messages);
  std::string bin = "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                    "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n";
  const float xyz[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
  bin.append(reinterpret_cast<const char*>(xyz), sizeof xyz);
  const std::int32_t tri[3] = {0, 1, 2};
  bin += char(3);
  bin.append(reinterpret_cast<const char*>(tri), sizeof tri);
  bin += std::string(13, '\x01');
  const LoadedMesh m_bin = meshlit::read_mesh_bytes(bin, "ply", "extra_binary.ply");
  EXPECT_EQ(m_bin.mesh.n_faces(), 1u);
  EXPECT_NE(joined(m_bin.report.messages).find("13 bytes after the header's elements not read"),
            std::string::npos) << joined(m_bin.report.messages);
  const LoadedMesh m_obj = meshlit::read_mesh_bytes(
      "v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1\nf 1//1 2 3//1\n", "obj", "mixed.obj");
  EXPECT_EQ(m_obj.file_normals_unusable, "not every face corner has one in it");
}

// A property meshlit does not read may come twice (a second "red" loses nothing): only x, y,
// z, nx, ny, nz and the index lists are held to one each (PlyPropertyTwice).
TEST(PlyHeader, aSecondPropertyMeshlitDoesNotReadIsHarmless) {
  const LoadedMesh m = meshlit::read_mesh_bytes(
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
      "property uchar red\nproperty uchar red\nelement face 1\nproperty list uchar int vertex_indices\n"
      "end_header\n0 0 0 1 1\n1 0 0 1 1\n0 1 0 1 1\n3 0 1 2\n",
      "ply", "red_twice.ply");
  EXPECT_EQ(m.mesh.n_faces(), 1u);
}

// ASCII STL is a stream of words: a facet written on one line was dropped without a word (a
// two-facet file read as one face, exit 0), and words after a keyword's own went unread.
TEST(StlTokens, aFacetOnOneLineIsRead) {
  const std::string stl =
      "solid x\nfacet normal 0 0 1 outer loop vertex 0 0 0 vertex 1 0 0 vertex 0 1 0 endloop endfacet\n"
      "facet normal 0 0 1\n outer loop vertex 1 0 0\n vertex 1 1 0\n vertex 0 1\n 0 endloop\n"
      "endfacet endsolid x\n";
  const LoadedMesh m = meshlit::read_mesh_bytes(stl, "stl", "one_line.stl");
  EXPECT_EQ(m.mesh.n_faces(), 2u) << joined(m.report.messages);
  EXPECT_EQ(m.file_vertex_count, 4u);
  EXPECT_EQ(m.face_line, (std::vector<std::uint32_t>{2, 3}));
}

// The facet normal is ignored, so one beyond double's range does not refuse the file (the
// word stream's first form did: "normal x is out of the range of a double").
TEST(StlTokens, aFacetNormalBeyondDoubleIsIgnored) {
  const std::string stl =
      "solid x\nfacet normal 1e400 0 -nan\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\n"
      "endloop\nendfacet\nendsolid x\n";
  EXPECT_EQ(meshlit::read_mesh_bytes(stl, "stl", "n.stl").mesh.n_faces(), 1u);
}

TEST(StlTokens, wordsOutOfPlaceAreRefusedWithTheirLine) {
  struct Case {
    const char* name;
    std::string facet;  // the second line on; a whole file around it
    std::string place, cause;
  };
  const Case cases[] = {
      {"fourthNumber", "facet normal 0 0 1\nouter loop\nvertex 0 0 0 5\n", "line 4",
       "'vertex' with a fourth number '5' (a vertex has x y z)"},
      {"facetWithoutNormal", "facet banana\nouter loop\nvertex 0 0 0\n", "line 2",
       "expected 'normal' after 'facet', found 'banana'"},
      {"outerWithoutLoop", "facet normal 0 0 1\nouter space\nvertex 0 0 0\n", "line 3",
       "expected 'loop' after 'outer', found 'space'"},
      {"normalOfTwoNumbers", "facet normal 0 0\nouter loop\nvertex 0 0 0\n", "line 3",
       "expected normal z, found 'outer'"},
  };
  for (const Case& c : cases) {
    const std::string stl = "solid x\n" + c.facet + "vertex 1 0 0\nvertex 0 1 0\nendloop\nendfacet\nendsolid x\n";
    try {
      (void)meshlit::read_mesh_bytes(stl, "stl", "words.stl");
      ADD_FAILURE() << c.name << ": read";
    } catch (const InputError& e) {
      EXPECT_EQ(e.place(), c.place) << c.name << ": " << e.what();
      EXPECT_EQ(e.cause(), c.cause) << c.name << ": " << e.what();
    }
  }
}

// A binary PLY whose header lines end in a lone CR: the body's first byte, a 0x0A, was taken
// for the LF of a CRLF after end_header and lost, every value after it read one byte early.
TEST(PlyLineEnds, binaryBodyAfterALoneCrHeaderKeepsItsFirstByte) {
  for (const std::string end : {"\r", "\n", "\r\n"}) {
    std::string h;
    for (const char* l : {"ply", "format binary_little_endian 1.0", "element vertex 3", "property uchar x",
                          "property uchar y", "property uchar z", "element face 1",
                          "property list uchar int vertex_indices", "end_header"})
      h += std::string(l) + end;
    const std::string body = std::string("\x0a\0\0\x01\0\0\0\x01\0", 9) + std::string("\x03", 1) +
                             std::string("\0\0\0\0\x01\0\0\0\x02\0\0\0", 12);
    const LoadedMesh m = meshlit::read_mesh_bytes(h + body, "ply", "cr_bin.ply");
    ASSERT_EQ(m.file_vertex_count, 3u);
    EXPECT_EQ(point(m, 0), Vec3d(10, 0, 0)) << "line ends of " << end.size() << " bytes";
    EXPECT_EQ(point(m, 1), Vec3d(1, 0, 0));
    EXPECT_EQ(point(m, 2), Vec3d(0, 1, 0));
  }
}

// VTK's point normals (legacy POINT_DATA NORMALS, .vtp PointData Normals) were never taken:
// "normals": {"vertex": "file"} said the file had none. Each face corner gets its vertex's.
TEST(VtkNormals, pointNormalsAreTheFilesVertexNormals) {
  struct Case {
    const char* name;
    const char* format;
    std::string text;
  };
  const char* normals = "0 0 1 0 0.6 0.8 0.6 0 0.8 0 0 -1";
  const Case cases[] = {
      {"legacy", "vtk",
       std::string("# vtk DataFile Version 3.0\nn\nASCII\nDATASET POLYDATA\nPOINTS 4 float\n"
                   "0 0 0 1 0 0 0 1 0 1 1 0\nPOLYGONS 1 4\n3 0 1 2\nTRIANGLE_STRIPS 1 4\n3 1 3 2\n"
                   "POINT_DATA 4\nNORMALS n float\n") + normals + "\n"},
      {"xml", "vtp",
       std::string("<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"1.0\">\n<PolyData>\n"
                   "<Piece NumberOfPoints=\"4\" NumberOfPolys=\"1\" NumberOfStrips=\"1\">\n"
                   "<PointData Normals=\"n\"><DataArray type=\"Float32\" Name=\"n\" NumberOfComponents=\"3\" "
                   "format=\"ascii\">") + normals + "</DataArray></PointData>\n"
                   "<Points><DataArray type=\"Float32\" NumberOfComponents=\"3\" format=\"ascii\">"
                   "0 0 0 1 0 0 0 1 0 1 1 0</DataArray></Points>\n"
                   "<Polys><DataArray type=\"Int32\" Name=\"connectivity\" format=\"ascii\">0 1 2</DataArray>"
                   "<DataArray type=\"Int32\" Name=\"offsets\" format=\"ascii\">3</DataArray></Polys>\n"
                   "<Strips><DataArray type=\"Int32\" Name=\"connectivity\" format=\"ascii\">1 3 2</DataArray>"
                   "<DataArray type=\"Int32\" Name=\"offsets\" format=\"ascii\">3</DataArray></Strips>\n"
                   "</Piece>\n</PolyData>\n</VTKFile>\n"},
  };
  const Vec3d n[4] = {Vec3d(0, 0, 1), Vec3d(0, 0.6f, 0.8f), Vec3d(0.6f, 0, 0.8f), Vec3d(0, 0, -1)};
  ScratchDir dir;
  for (const Case& c : cases) {
    const std::string path = dir.file(std::string("normals.") + c.format);
    write_text(path, c.text);
    const LoadedMesh m = meshlit::read_mesh_file(path);
    EXPECT_EQ(m.file_normals_unusable, "") << c.name;
    EXPECT_EQ(m.file_corner_normals, (std::vector<Vec3d>{n[0], n[1], n[2], n[1], n[3], n[2]})) << c.name;
  }
}

// Which vertex a face naming several twice is dropped for: the first, in the face's order,
// that appears again later (1 here, though 2 is the first to be met a second time).
TEST(FaceRules, aFaceNamingVerticesTwiceNamesTheFirstOneThatRecurs) {
  const std::string obj = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nv 2 0 0\nf 1 2 3 2 4 1 5\nf 1 2 3\n";
  const LoadedMesh m = meshlit::read_mesh_bytes(obj, "obj", "twice.obj");
  ASSERT_EQ(m.report.messages.size(), 1u);
  EXPECT_NE(m.report.messages[0].find("vertex 1 appears twice"), std::string::npos)
      << m.report.messages[0];
}

// ---------------------------------------------------------------- writing

class WriteRoundTrip : public ::testing::Test {
 protected:
  void SetUp() override {
    in_ = meshlit::read_mesh_file(data("roundtrip.obj"));
    table_ = meshlit::face_table(in_.mesh);
    meshlit::compute_normals(table_, meshlit::NormalOptions{}, normals_);
    ASSERT_EQ(normals_.vertex.size(), in_.mesh.n_vertices());
  }
  ScratchDir dir_;
  LoadedMesh in_;
  FaceTable table_;
  meshlit::Normals<double> normals_;
};

TEST_F(WriteRoundTrip, ObjWithNormalsKeepsPositionsBitForBitAndNormalsToNineDigits) {
  const std::string out = dir_.file("normals.obj");
  meshlit::write_mesh_file(out, in_, table_, &normals_);
  const LoadedMesh back = meshlit::read_mesh_file(out);
  expect_same_points_bitwise(in_, back);
  EXPECT_EQ(mesh_faces(back.mesh), mesh_faces(in_.mesh));
  EXPECT_FALSE(back.report.changed()) << joined(back.report.messages);
  ASSERT_EQ(back.file_corner_normals.size(), table_.corner_vertex.size())
      << "every corner written as v//vn";
  for (std::size_t c = 0; c < table_.corner_vertex.size(); ++c) {
    const Vec3d& want = normals_.vertex[table_.corner_vertex[c]];
    const Vec3d& got = back.file_corner_normals[c];
    for (int k = 0; k < 3; ++k) {
      EXPECT_EQ(g9(got[k]), g9(want[k])) << "corner " << c << " component " << k;
      EXPECT_NEAR(got[k], want[k], 1e-8) << "corner " << c << " component " << k;
    }
  }
  EXPECT_EQ(dir_.names(), std::vector<std::string>{"normals.obj"}) << "no partial file left";
}

TEST_F(WriteRoundTrip, PlyWithNormalsKeepsPositionsBitForBitAndNormalsAsFloats) {
  const std::string out = dir_.file("normals.ply");
  meshlit::write_mesh_file(out, in_, table_, &normals_);
  const LoadedMesh back = meshlit::read_mesh_file(out);
  EXPECT_EQ(back.format, "ply-binary-le");
  expect_same_points_bitwise(in_, back);
  EXPECT_EQ(mesh_faces(back.mesh), mesh_faces(in_.mesh));
  ASSERT_EQ(back.file_corner_normals.size(), table_.corner_vertex.size());
  for (std::size_t c = 0; c < table_.corner_vertex.size(); ++c) {
    const Vec3d& want = normals_.vertex[table_.corner_vertex[c]];
    const Vec3d& got = back.file_corner_normals[c];
    for (int k = 0; k < 3; ++k)
      EXPECT_EQ(got[k], static_cast<double>(static_cast<float>(want[k])))
          << "corner " << c << " component " << k;
  }
  EXPECT_EQ(dir_.names(), std::vector<std::string>{"normals.ply"}) << "no partial file left";
}

TEST_F(WriteRoundTrip, WithoutNormalsEveryDoubleFormatKeepsPositionsBitForBit) {
  for (const std::string ext : {"obj", "off", "ply", "om"}) {
    SCOPED_TRACE(ext);
    const std::string out = dir_.file("plain." + ext);
    meshlit::write_mesh_file(out, in_, table_, nullptr);
    const LoadedMesh back = meshlit::read_mesh_file(out);
    expect_same_points_bitwise(in_, back);
    ASSERT_EQ(back.mesh.n_faces(), in_.mesh.n_faces());
    if (ext == "om") {  // OpenMesh's own format: the faces' first corner is not promised
      EXPECT_EQ(rotated_to_smallest(mesh_faces(back.mesh)),
                rotated_to_smallest(mesh_faces(in_.mesh)));
    } else {
      EXPECT_EQ(mesh_faces(back.mesh), mesh_faces(in_.mesh));
    }
    EXPECT_TRUE(back.file_corner_normals.empty());
  }
  EXPECT_EQ(dir_.names(),
            (std::vector<std::string>{"plain.obj", "plain.off", "plain.om", "plain.ply"}))
      << "no partial file left";
}

// A one-face mesh whose face has 256 vertices, more than a binary PLY's uchar count holds.
LoadedMesh polygon_of_256() {
  std::vector<std::array<double, 3>> points;
  std::vector<int> face;
  for (int i = 0; i < 256; ++i) {
    const double a = 2 * 3.14159265358979323846 * i / 256;
    points.push_back({std::cos(a), std::sin(a), 0.0});
    face.push_back(i);
  }
  return meshlit::mesh_from_polygons(points, {face}, "polygon_of_256");
}

TEST(WriteFailure, IntoAMissingDirectoryThrowsAndLeavesNoFile) {
  ScratchDir dir;
  const LoadedMesh m = meshlit::read_mesh_file(data("ok_cube.obj"));
  const FaceTable t = meshlit::face_table(m.mesh);
  const std::string out = dir.file("no_such_directory/out.obj");
  try {
    meshlit::write_mesh_file(out, m, t, nullptr);
    ADD_FAILURE() << "wrote " << out;
  } catch (const meshlit::OutputError& e) {  // an output, not bad input: exit 1
    EXPECT_EQ(e.file(), out);
    EXPECT_NE(std::string(e.what()).find("cannot create: No such file"), std::string::npos)
        << e.what();
  }
  EXPECT_FALSE(fs::exists(out));
  EXPECT_TRUE(dir.names().empty()) << "nothing appears, not even the directory";
}

TEST(WriteFailure, UnknownExtensionThrowsAndLeavesNoFile) {
  ScratchDir dir;
  const LoadedMesh m = meshlit::read_mesh_file(data("ok_cube.obj"));
  const FaceTable t = meshlit::face_table(m.mesh);
  const std::string out = dir.file("out.xyz");
  EXPECT_THROW(meshlit::write_mesh_file(out, m, t, nullptr), InputError);
  EXPECT_TRUE(dir.names().empty());
}

TEST(WriteFailure, ADirectoryInTheWayIsNotClobbered) {
  ScratchDir dir;
  const LoadedMesh m = meshlit::read_mesh_file(data("ok_cube.obj"));
  const FaceTable t = meshlit::face_table(m.mesh);
  const std::string out = dir.file("in_the_way.obj");
  fs::create_directory(out);
  write_text(out + "/keep.txt", "keep me\n");
  try {
    meshlit::write_mesh_file(out, m, t, nullptr);
    ADD_FAILURE() << "replaced the directory " << out;
  } catch (const meshlit::OutputError& e) {
    EXPECT_EQ(e.file(), out);
    EXPECT_NE(std::string(e.what()).find("is a directory, not a regular file"), std::string::npos)
        << e.what();
  }
  EXPECT_TRUE(fs::is_directory(out));
  EXPECT_EQ(read_text(out + "/keep.txt"), "keep me\n");
  EXPECT_EQ(dir.names(), std::vector<std::string>{"in_the_way.obj"}) << "no partial file left";
}

TEST(WriteFailure, ALongestNameIsReplacedAndNoTemporaryLeft) {
  // An existing output whose name leaves no room for a temporary's suffix: the temporary's
  // name is shortened, never the output's (a failed write keeping the old file is in
  // atomic_file_test.cpp, on a filesystem whose writes fail).
  ScratchDir dir;
  const LoadedMesh m = polygon_of_256();
  const FaceTable t = meshlit::face_table(m.mesh);
  const std::string out = dir.file(std::string(250, 'k') + ".ply");
  write_text(out, "the previous output\n");
  meshlit::write_mesh_file(out, m, t, nullptr);
  EXPECT_EQ(meshlit::read_mesh_file(out).mesh.n_faces(), 1u);
  EXPECT_EQ(dir.names(), std::vector<std::string>{std::string(250, 'k') + ".ply"})
      << "no partial file left";
}

// meshlit-normals' PLY: a cube with creases at its 90-degree edges has 24 vertices (8 corners x
// 3 sides), the file's 8 first in their order, each with its side's axis as normal.
TEST(WriteNormals, creasedCubePlySplitsCornerVertices) {
  ScratchDir dir;
  const LoadedMesh m = meshlit::read_mesh_file(data("ok_cube.obj"));
  const FaceTable t = meshlit::face_table(m.mesh, true);
  meshlit::Normals<double> n;
  meshlit::compute_normals(
      t, {meshlit::FaceNormalMethod::newell, meshlit::VertexWeighting::angle, 60}, n);
  const std::string out = dir.file("creased.ply");
  meshlit::write_mesh_file(out, m, t, &n);
  const LoadedMesh back = meshlit::read_mesh_file(out);
  ASSERT_EQ(back.mesh.n_vertices(), 24u);
  for (std::size_t v = 0; v < 8; ++v)
    EXPECT_EQ(back.mesh.point(Mesh::VertexHandle(int(v))),
              m.mesh.point(Mesh::VertexHandle(int(v))));
  ASSERT_EQ(back.file_corner_normals.size(), 24u);
  for (const meshlit::Vec3d& fn : back.file_corner_normals)
    EXPECT_NEAR(std::abs(fn[0]) + std::abs(fn[1]) + std::abs(fn[2]), 1.0, 1e-7);  // an axis
}

// ---------------------------------------------------------------- the file's topology out

// A file's own v and f lines (1-based plain indices), read here by hand: what the written
// meshes are checked against, independently of meshlit's reader.
struct ObjByHand {
  std::vector<Vec3d> points;
  Faces faces;
};
ObjByHand obj_by_hand(const std::string& path) {
  ObjByHand d;
  std::istringstream in(read_text(path));
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream s(line);
    std::string tag;
    s >> tag;
    if (tag == "v") {
      double x, y, z;
      s >> x >> y >> z;
      d.points.emplace_back(x, y, z);
    } else if (tag == "f") {
      d.faces.emplace_back();
      for (long i; s >> i;) d.faces.back().push_back(std::uint32_t(i - 1));
    }
  }
  return d;
}

// Edges of `faces` (as vertex pairs) used by exactly one face.
std::size_t boundary_edges_of(const Faces& faces) {
  std::map<std::pair<std::uint32_t, std::uint32_t>, int> uses;
  for (const auto& f : faces)
    for (std::size_t i = 0; i < f.size(); ++i) {
      const std::uint32_t a = f[i], b = f[(i + 1) % f.size()];
      ++uses[{std::min(a, b), std::max(a, b)}];
    }
  std::size_t n = 0;
  for (const auto& [edge, count] : uses) n += count == 1 ? 1 : 0;
  return n;
}

// The uniform vertex normal the contract gives file vertex v: the mean of the unit normals
// (textbook Newell sum, right-hand rule) of every face naming v in the file.
Vec3d uniform_normal_by_hand(const ObjByHand& d, std::uint32_t v) {
  Vec3d sum(0);
  for (const auto& f : d.faces) {
    if (std::find(f.begin(), f.end(), v) == f.end()) continue;
    Vec3d n(0);
    for (std::size_t i = 0; i < f.size(); ++i)
      n += OpenMesh::cross(d.points[f[i]], d.points[f[(i + 1) % f.size()]]);
    sum += n.normalized();
  }
  return sum.normalized();
}

struct TopologyWriteCase {
  const char* name;
  const char* ext;
  bool normals;
  double crease;
  std::size_t vertices;  // in the written file
};
void PrintTo(const TopologyWriteCase& c, std::ostream* os) {
  *os << c.name;
}

// The box whose +z and +x faces are reversed (OpenMesh refuses some of its faces; the loader
// copies 5 vertices): written, it has the file's 8 vertices and 6 faces on them, closed.
// Only PLY with creases splits vertices: one per corner and side, the box's edges being
// creases at 60 degrees (8 x 3 = 24).
const TopologyWriteCase kTopologyWrite[] = {
    {"objWithNormals", "obj", true, 180, 8},   {"offWithNormals", "off", true, 180, 8},
    {"plyWithNormals", "ply", true, 180, 8},   {"objPlain", "obj", false, 180, 8},
    {"offPlain", "off", false, 180, 8},        {"plyPlain", "ply", false, 180, 8},
    {"objCreased60", "obj", true, 60, 8},      {"offCreased60", "off", true, 60, 8},
    {"plyCreased60SplitsCorners", "ply", true, 60, 24},
};

class WriteFileTopology : public ::testing::TestWithParam<TopologyWriteCase> {};

TEST_P(WriteFileTopology, cubeInconsistentWindingKeepsTheFileVerticesAndFaces) {
  const TopologyWriteCase& c = GetParam();
  const std::string in = data("fix_cube_inconsistent_winding.obj");
  const ObjByHand file = obj_by_hand(in);
  ASSERT_EQ(file.points.size(), 8u);
  const LoadedMesh m = meshlit::read_mesh_file(in);
  ASSERT_GT(m.mesh.n_vertices(), 8u) << "the loader copied vertices";
  const FaceTable t = meshlit::face_table(m, c.crease < 180);
  meshlit::Normals<double> n;
  meshlit::compute_normals(
      t, {meshlit::FaceNormalMethod::newell, meshlit::VertexWeighting::uniform, c.crease}, n);
  ScratchDir dir;
  const std::string out = dir.file(std::string("box.") + c.ext);
  meshlit::write_mesh_file(out, m, t, c.normals ? &n : nullptr);
  const LoadedMesh back = meshlit::read_mesh_file(out);
  EXPECT_EQ(back.file_vertex_count, c.vertices);
  ASSERT_EQ(back.mesh.n_faces(), file.faces.size());
  const Faces written = file_faces(back);  // in the written file's own indices
  if (c.vertices == file.points.size()) {
    EXPECT_EQ(written, file.faces) << "the file's face indices";
    EXPECT_EQ(boundary_edges_of(written), 0u) << "closed, as the file is";
    for (std::size_t v = 0; v < file.points.size(); ++v)
      EXPECT_EQ(point(back, v), file.points[v]) << "vertex " << v;
  }
  // Every corner is at its file vertex's position, with the normal the contract gives it.
  ASSERT_EQ(written.size(), file.faces.size());
  std::size_t corner = 0;
  for (std::size_t f = 0; f < file.faces.size(); ++f) {
    ASSERT_EQ(written[f].size(), file.faces[f].size());
    for (std::size_t k = 0; k < file.faces[f].size(); ++k, ++corner) {
      const std::uint32_t fv = file.faces[f][k];
      EXPECT_EQ(point(back, written[f][k]), file.points[fv]) << "face " << f << " corner " << k;
      if (!c.normals || std::string(c.ext) == "off") continue;
      ASSERT_EQ(back.file_corner_normals.size(), 24u);
      Vec3d want = uniform_normal_by_hand(file, fv);
      if (c.crease < 180) {  // every corner on its own: its face's normal
        const ObjByHand one{file.points, {file.faces[f]}};
        want = uniform_normal_by_hand(one, fv);
      }
      for (int i = 0; i < 3; ++i)
        EXPECT_NEAR(back.file_corner_normals[corner][i], want[i], 1e-7)
            << "face " << f << " corner " << k;
    }
  }
  if (!c.normals || std::string(c.ext) == "off") {
    EXPECT_TRUE(back.file_corner_normals.empty());
  }
}

INSTANTIATE_TEST_SUITE_P(Cases, WriteFileTopology, ::testing::ValuesIn(kTopologyWrite),
                         [](const ::testing::TestParamInfo<TopologyWriteCase>& info) {
                           return std::string(info.param.name);
                         });

// ---------------------------------------------------------------- meshlit-info's counts

// On the file's topology: an edge is a pair of file vertices, whatever copies the loader made.
// Every figure below is worked out by hand from the file.
struct InfoCase {
  const char* file;
  std::size_t vertices, faces, edges, boundary, non_manifold_edges, flipped;
  std::size_t non_manifold_vertices;
  bool closed;
};
void PrintTo(const InfoCase& c, std::ostream* os) {
  *os << c.file;
}

const InfoCase kInfo[] = {
    // a box, two faces reversed: 12 edges, each with two faces; the 6 between a reversed and
    // an outward face are flipped (the edge +z/+x joins two reversed faces: not flipped);
    // every corner's 3 faces make one fan. Closed, whatever the winding.
    {"fix_cube_inconsistent_winding.obj", 8, 6, 12, 0, 0, 6, 0, true},
    // the same box wound outward
    {"ok_cube.obj", 8, 6, 12, 0, 0, 0, 0, true},
    // three triangles on edge 1-2 (0-1 here): 7 edges, 6 of them with one face; at vertices
    // 0 and 1 the three faces are one fan through the shared edge
    {"fix_nonmanifold_edge.obj", 5, 3, 7, 6, 1, 0, 0, false},
    // a closed tetrahedron with its last face reversed: its 3 edges are flipped
    {"fix_flipped_tetra.obj", 4, 4, 6, 0, 0, 3, 0, true},
    // two triangles on edge 1-2, both traversing it 1 -> 2
    {"fix_flipped_strip.obj", 4, 2, 5, 4, 0, 1, 0, false},
    // two triangles sharing only vertex 0: two fans there
    {"ok_bowtie.obj", 5, 2, 6, 6, 0, 0, 1, false},
};

class Info : public ::testing::TestWithParam<InfoCase> {};

TEST_P(Info, countsOnTheFileTopology) {
  const InfoCase& c = GetParam();
  const LoadedMesh m = meshlit::read_mesh_file(data(c.file));
  const meshlit::MeshInfo i = meshlit::mesh_info(m);
  EXPECT_EQ(i.vertices, c.vertices);
  EXPECT_EQ(i.faces, c.faces);
  EXPECT_EQ(i.edges, c.edges);
  EXPECT_EQ(i.boundary_edges, c.boundary);
  EXPECT_EQ(i.non_manifold_edges, c.non_manifold_edges);
  EXPECT_EQ(i.flipped_edges, c.flipped);
  EXPECT_EQ(i.winding_consistent(), c.flipped == 0);
  EXPECT_EQ(i.non_manifold_vertices, c.non_manifold_vertices);
  EXPECT_EQ(i.closed(), c.closed);
  EXPECT_EQ(i.isolated_vertices, 0u);
}

INSTANTIATE_TEST_SUITE_P(Files, Info, ::testing::ValuesIn(kInfo),
                         [](const ::testing::TestParamInfo<InfoCase>& info) {
                           return test_name(info.param.file);
                         });

// ---------------------------------------------------------------- regressions

// Seen while writing these tests: a face naming a vertex defined further on failed with "the
// file has 0 vertices", and 1e-400 (an underflow, 0 to double) was "out of range".
TEST(Regression, objForwardReferenceAndUnderflowLoad) {
  const LoadedMesh m = meshlit::read_mesh_file(data("ok_forward_reference.obj"));
  ASSERT_EQ(m.mesh.n_faces(), 1u);
  EXPECT_EQ(m.mesh.point(Mesh::VertexHandle(2))[1], 0.0);
  EXPECT_FALSE(m.report.changed());
}

// "OFF 3 1 0" on one line was refused.
TEST(Regression, offCountsOnTheHeaderLine) {
  const LoadedMesh m = meshlit::read_mesh_file(data("ok_counts_on_header.off"));
  EXPECT_EQ(m.mesh.n_vertices(), 3u);
  EXPECT_EQ(m.mesh.n_faces(), 1u);
}

// A NaN among a file's normals went into file_corner_normals unchecked.
TEST(Regression, nanFileNormalIsIgnoredAndSaid) {
  const LoadedMesh m = meshlit::read_mesh_file(data("ok_nan_normal.obj"));
  EXPECT_TRUE(m.file_corner_normals.empty());
  ASSERT_EQ(m.report.messages.size(), 1u);
  EXPECT_NE(m.report.messages[0].find("not finite"), std::string::npos) << m.report.messages[0];
}

// read_vtk.cpp:47 turns vtkObject's global warning display off, and in VTK 9.1 vtkErrorMacro
// does nothing at all while it is off (vtkSetGet.h:683 guards the whole macro, including
// the InvokeEvent(ErrorEvent) that ErrorCatcher observes). So errors.first is always empty and
// a .vtp that VTK cannot parse is reported as "no points: the mesh is empty".
TEST(Regression, vtkReadErrorsAreReportedAsSuch) {
  const std::optional<InputError> e = read_error(data("bad_not_xml.vtp"));
  ASSERT_TRUE(e.has_value());
  EXPECT_NE(e->cause().find("VTK could not read"), std::string::npos) << e->what();
}

// An empty .off or .ply fails at "line 0" (TextCursor::fail and read_off's
// next_content_line use the line number before any line was read). The empty file as a whole
// is at fault: place "" as errors.hpp describes (an empty .obj or .stl already does that).
TEST(Regression, emptyTextFileIsNotBlamedOnLineZero) {
  for (const char* file : {"bad_empty.off", "bad_empty.ply"}) {
    SCOPED_TRACE(file);
    const std::optional<InputError> e = read_error(data(file));
    ASSERT_TRUE(e.has_value());
    EXPECT_EQ(e->place(), "") << e->what();
  }
}

// mesh.hpp: "Every change is counted and each one is also described in messages". A split
// triangle strip is counted (read_vtk.cpp:107) but not described.
TEST(Regression, triangleStripSplitIsDescribed) {
  const LoadedMesh m = meshlit::read_mesh_file(data("ok_strip.vtk"));
  ASSERT_EQ(m.report.triangle_strips_split, 1u);
  ASSERT_FALSE(m.report.messages.empty());
  EXPECT_NE(m.report.messages[0].find("strip 0"), std::string::npos) << m.report.messages[0];
}

// builder.cpp:137-143: when the face still fails after the targeted copies, every vertex is
// copied afresh, and the copies made in the first attempt stay in the mesh, isolated (and are
// counted in vertices_duplicated). Expected from OpenMesh's add_face ("patch re-linking
// failed" at the bowtie vertex); see the comment in fix_orphan_copy.obj.
TEST(Regression, noCopyIsLeftIsolated) {
  const LoadedMesh m = meshlit::read_mesh_file(data("fix_orphan_copy.obj"));
  EXPECT_EQ(m.mesh.n_faces(), 7u);
  EXPECT_EQ(m.report.faces_split_off, 1u) << joined(m.report.messages);
  std::size_t isolated = 0;
  for (std::size_t v = m.file_vertex_count; v < m.mesh.n_vertices(); ++v)
    if (m.mesh.is_isolated(Mesh::VertexHandle(static_cast<int>(v)))) {
      ++isolated;
      ADD_FAILURE() << "copy " << v << " of file vertex " << m.file_vertex[v] << " is isolated";
    }
  EXPECT_EQ(m.report.vertices_duplicated, m.mesh.n_vertices() - m.file_vertex_count - isolated);
}

// A PLY face of more than 255 vertices used to throw std::length_error: its count does not fit
// the usual uchar, so the writer switches to uint counts, and the file reads back.
TEST(Regression, plyFaceOver255VerticesRoundTrips) {
  ScratchDir dir;
  const LoadedMesh m = polygon_of_256();
  const FaceTable t = meshlit::face_table(m.mesh);
  const std::string out = dir.file("big_face.ply");
  meshlit::write_mesh_file(out, m, t, nullptr);
  const LoadedMesh back = meshlit::read_mesh_file(out);
  ASSERT_EQ(back.mesh.n_faces(), 1u);
  EXPECT_EQ(back.mesh.valence(Mesh::FaceHandle(0)), 256u);
  for (std::size_t v = 0; v < 256; ++v)
    EXPECT_EQ(back.mesh.point(Mesh::VertexHandle(int(v))),
              m.mesh.point(Mesh::VertexHandle(int(v))));
}

// Reads `path` in a child process (a death test): exit 0 for an InputError, 1 when the file
// loads, 2 for any other exception; a crash is a signal.
void expect_input_error_in_child(const std::string& path) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  auto child = [&path] {
    int code = 1;
    try {
      (void)meshlit::read_mesh_file(path);
    } catch (const InputError&) {
      code = 0;
    } catch (...) {
      code = 2;
    }
    std::_Exit(code);
  };
  EXPECT_EXIT(child(), ::testing::ExitedWithCode(0), "")
      << path << " (exit 1: loaded without an error; 2: threw something else; a signal: "
      << "crashed)";
}

// VTK 9.1's vtkPolyDataReader crashes (SIGSEGV, seen through python3-vtk9 on this machine) on
// a POLYGONS section that ends early. read_vtk_polydata hands the file straight to it, so
// read_mesh_file takes the process down instead of throwing.
TEST(RegressionDeathTest, truncatedLegacyVtkIsAnErrorNotACrash) {
  expect_input_error_in_child(data("bad_truncated_polygons.vtk"));
}

// With one index missing from the last polygon VTK does not fail at all: it hands back the
// polygon with a made-up last index ([1 4 1] here), which the builder then drops as a face of
// two vertices. A truncated file loads as a "recoverable" one.
TEST(RegressionDeathTest, truncatedLegacyPolygonListIsAnError) {
  expect_input_error_in_child(data("bad_truncated_polygon_list.vtk"));
}

}  // namespace
