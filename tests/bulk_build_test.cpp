// detail::build_connectivity (meshio/bulk_build.hpp) against OpenMesh's own add_face: for a
// clean face list, every halfedge, face and vertex array must be the one that adding the faces
// one by one leaves (the same numbering, links and chosen halfedges), so that nothing
// downstream can tell the two builds apart; any other list is refused with the mesh untouched.
// The expectation is OpenMesh's, not this code's.

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <cstdint>
#include <functional>
#include <iterator>
#include <random>
#include <string>
#include <vector>

#include "meshio/bulk_build.hpp"
#include "meshio/generators.hpp"
#include "meshio/mesh.hpp"
#include "meshio/omerr_capture.hpp"
#include "meshio/errors.hpp"
#include "meshio/face_adder.hpp"
#include "meshio/read.hpp"

namespace meshlit {
namespace {

struct FaceList {
  std::size_t vertices = 0;
  std::vector<std::vector<std::uint32_t>> faces;
};

FaceList faces_of(const Mesh& m) {
  FaceList l;
  l.vertices = m.n_vertices();
  for (const auto f : m.faces()) {
    std::vector<std::uint32_t> face;
    for (const auto v : m.fv_range(f)) face.push_back(std::uint32_t(v.idx()));
    l.faces.push_back(face);
  }
  return l;
}

// The faces in another order, each starting at another corner: the order add_face meets them
// in decides how fans merge on the way, which the result must not depend on.
FaceList shuffled(FaceList l, unsigned seed) {
  std::mt19937 rng(seed);
  std::shuffle(l.faces.begin(), l.faces.end(), rng);
  for (auto& f : l.faces) std::rotate(f.begin(), f.begin() + rng() % f.size(), f.end());
  return l;
}

Mesh with_vertices(std::size_t n) {
  Mesh m;
  for (std::size_t v = 0; v < n; ++v) m.add_vertex(Vec3d(double(v), 0, 0));
  return m;
}

Mesh one_by_one(const FaceList& l) {
  Mesh m = with_vertices(l.vertices);
  detail::OmerrCapture quiet;
  for (const auto& f : l.faces) {
    std::vector<Mesh::VertexHandle> h;
    for (std::uint32_t v : f) h.emplace_back(int(v));
    EXPECT_TRUE(m.add_face(h).is_valid()) << "the case's list is not clean";
  }
  return m;
}

bool at_once(const FaceList& l, Mesh& m) {
  std::vector<std::uint32_t> start{0}, corners;
  for (const auto& f : l.faces) {
    corners.insert(corners.end(), f.begin(), f.end());
    start.push_back(std::uint32_t(corners.size()));
  }
  m = with_vertices(l.vertices);
  return detail::build_connectivity(m, start, corners);
}

void expect_same(const Mesh& want, const Mesh& got) {
  ASSERT_EQ(want.n_vertices(), got.n_vertices());
  ASSERT_EQ(want.n_edges(), got.n_edges());
  ASSERT_EQ(want.n_faces(), got.n_faces());
  std::size_t wrong = 0;
  for (const auto h : want.halfedges()) {
    const Mesh::HalfedgeHandle g(h.idx());
    wrong += want.to_vertex_handle(h) != got.to_vertex_handle(g) ||
             want.next_halfedge_handle(h) != got.next_halfedge_handle(g) ||
             want.prev_halfedge_handle(h) != got.prev_halfedge_handle(g) ||
             want.face_handle(h) != got.face_handle(g);
  }
  for (const auto f : want.faces())
    wrong += want.halfedge_handle(f) != got.halfedge_handle(Mesh::FaceHandle(f.idx()));
  std::size_t wrong_vertex = 0;
  for (const auto v : want.vertices())
    wrong_vertex += want.halfedge_handle(v) != got.halfedge_handle(Mesh::VertexHandle(v.idx()));
  EXPECT_EQ(wrong, 0u) << "halfedges or faces that differ from add_face's";
  EXPECT_EQ(wrong_vertex, 0u) << "vertices whose halfedge differs from add_face's";
}

struct CleanCase {
  const char* name;
  std::function<FaceList()> make;
};

FaceList triangle() { return {3, {{0, 1, 2}}}; }
FaceList twoTriangles() { return {4, {{0, 1, 2}, {2, 1, 3}}}; }
// A vertex whose fan is open: its gap is the boundary.
FaceList openFan() { return {6, {{0, 1, 2}, {0, 2, 3}, {0, 3, 4}, {0, 4, 5}}}; }
FaceList tetrahedron() { return {4, {{0, 2, 1}, {0, 1, 3}, {1, 2, 3}, {2, 0, 3}}}; }
// Unused vertices (1 and 4) among used ones keep no halfedge.
FaceList isolatedVertices() { return {6, {{0, 2, 3}, {3, 2, 5}}}; }

const CleanCase kClean[] = {
    {"triangle", triangle},
    {"twoTriangles", twoTriangles},
    {"openFan", openFan},
    {"tetrahedron", tetrahedron},
    {"isolatedVertices", isolatedVertices},
    {"cubeOfQuads", [] { return faces_of(make_cube()); }},
    {"quadTorus", [] { return faces_of(make_quad_torus(12)); }},
    {"openHeightField", [] { return faces_of(make_height_field(9)); }},
    {"icosphere", [] { return faces_of(make_surface({Surface::sphere, 3}).mesh); }},
    {"uvSpherePoles", [] { return faces_of(make_surface({Surface::uvsphere, 10}).mesh); }},
    {"torus", [] { return faces_of(make_surface({Surface::torus, 24}).mesh); }},
    {"shuffledTorus", [] { return shuffled(faces_of(make_surface({Surface::torus, 24}).mesh), 1); }},
    {"shuffledHeightField", [] { return shuffled(faces_of(make_height_field(9)), 2); }},
    {"shuffledIcosphere",
     [] { return shuffled(faces_of(make_surface({Surface::sphere, 3}).mesh), 3); }},
    {"shuffledQuadTorus", [] { return shuffled(faces_of(make_quad_torus(12)), 4); }},
};

class CleanList : public testing::TestWithParam<CleanCase> {};

TEST_P(CleanList, isBuiltExactlyAsAddFaceBuildsIt) {
  const FaceList l = GetParam().make();
  Mesh got;
  ASSERT_TRUE(at_once(l, got));
  expect_same(one_by_one(l), got);
}

INSTANTIATE_TEST_SUITE_P(BulkBuild, CleanList, testing::ValuesIn(kClean),
                         [](const auto& info) { return std::string(info.param.name); });

struct UncleanCase {
  const char* name;
  FaceList list;
};

const UncleanCase kUnclean[] = {
    // Three faces on the edge 0-1.
    {"finEdge", {5, {{0, 1, 2}, {1, 0, 3}, {0, 1, 4}}}},
    // The second face runs along 0-1 the same way as the first.
    {"flippedNeighbour", {4, {{0, 1, 2}, {0, 1, 3}}}},
    {"sameFaceTwice", {3, {{0, 1, 2}, {1, 2, 0}}}},
    // Two fans meet at vertex 0 only.
    {"bowtie", {5, {{0, 1, 2}, {0, 3, 4}}}},
    // Two closed tetrahedra that share vertex 0: two closed fans, no boundary at 0 at all.
    {"twoClosedFansAtAVertex",
     {7, {{0, 2, 1}, {0, 1, 3}, {1, 2, 3}, {2, 0, 3}, {0, 5, 4}, {0, 4, 6}, {4, 5, 6}, {5, 0, 6}}}},
    // A closed fan and an open one at vertex 0.
    {"closedAndOpenFanAtAVertex",
     {6, {{0, 2, 1}, {0, 1, 3}, {1, 2, 3}, {2, 0, 3}, {0, 4, 5}}}},
};

class UncleanList : public testing::TestWithParam<UncleanCase> {};

TEST_P(UncleanList, isRefusedWithTheMeshUntouched) {
  Mesh m;
  EXPECT_FALSE(at_once(GetParam().list, m));
  EXPECT_EQ(m.n_vertices(), GetParam().list.vertices);
  EXPECT_EQ(m.n_edges(), 0u);
  EXPECT_EQ(m.n_faces(), 0u);
}

INSTANTIATE_TEST_SUITE_P(BulkBuild, UncleanList, testing::ValuesIn(kUnclean),
                         [](const auto& info) { return std::string(info.param.name); });

// Every file the suite reads, through the readers themselves: where the reader made no copies
// (the list was clean, or OpenMesh took each face on the shared vertices), its mesh is add_face's
// of the same list, array for array; where it made copies, its faces one by one again must make
// the same ones.
TEST(BulkBuild, everyTestFileIsWhatAddFaceMakesOfIt) {
  std::size_t compared = 0;
  for (const char* dir : {MESHLIT_TEST_DATA, MESHLIT_SAMPLE_DATA "/meshes"})
    for (const auto& entry : std::filesystem::directory_iterator(dir)) {
      const std::string path = entry.path().string(), name = entry.path().filename().string();
      const std::string ext = entry.path().extension().string();
      const bool mesh_file = ext == ".obj" || ext == ".off" || ext == ".ply" || ext == ".stl" ||
                             ext == ".om" || ext == ".vtp" || ext == ".vtk";
      if (name.rfind("bad_", 0) == 0 || !mesh_file) continue;
      SCOPED_TRACE(name);
      LoadedMesh m;
      try {
        m = read_mesh_file(path);
      } catch (const meshlit::InputError&) {
        continue;  // not every file in tests/data is meant to load
      }
      FaceList l;
      l.vertices = m.mesh.n_vertices();
      for (std::size_t f = 0; f + 1 < m.face_start.size(); ++f)
        l.faces.emplace_back(m.corner_vertex.begin() + m.face_start[f],
                             m.corner_vertex.begin() + m.face_start[f + 1]);
      // The copies as the reader made them: vertices past the file's, in the list already.
      Mesh want = with_vertices(l.vertices);
      detail::OmerrCapture quiet;
      for (const auto& f : l.faces) {
        std::vector<Mesh::VertexHandle> h;
        for (std::uint32_t v : f) h.emplace_back(int(v));
        ASSERT_TRUE(want.add_face(h).is_valid());
      }
      expect_same(want, m.mesh);
      ++compared;
    }
  EXPECT_GT(compared, 30u);
}

// detail::FaceAdder (meshio/face_adder.hpp) against OpenMesh's add_face, face by face, on lists
// that OpenMesh takes and refuses in every way: random faces over a few vertices (bowties, fins,
// flipped neighbours, closed fans, patches relinked between two edges already there), and the
// faces of closed meshes in shuffled orders, some flipped or repeated. Each face must be taken or
// refused as add_face does, and the mesh left must be add_face's, array for array.
TEST(FaceAdder, takesAndRefusesEveryFaceAsAddFaceDoes) {
  std::mt19937 rng(20261222);
  const FaceList closed[] = {tetrahedron(), faces_of(make_cube()),
                             faces_of(make_surface({Surface::sphere, 1}).mesh),
                             faces_of(make_quad_torus(4))};
  std::size_t taken = 0, refused = 0;
  detail::OmerrCapture quiet;
  for (int round = 0; round < 3000; ++round) {
    FaceList l;
    if (round % 2) {
      l.vertices = 4 + rng() % 10;
      const std::size_t faces = 1 + rng() % 40;
      std::vector<std::uint32_t> all(l.vertices);
      for (std::uint32_t v = 0; v < all.size(); ++v) all[v] = v;
      for (std::size_t f = 0; f < faces; ++f) {
        std::shuffle(all.begin(), all.end(), rng);
        const std::size_t n = rng() % 4 ? 3 : std::min<std::size_t>(l.vertices, 4 + rng() % 2);
        l.faces.emplace_back(all.begin(), all.begin() + std::ptrdiff_t(n));
      }
    } else {
      l = shuffled(closed[rng() % std::size(closed)], unsigned(rng()));
      for (auto& f : l.faces)
        if (rng() % 8 == 0) std::reverse(f.begin(), f.end());
      for (std::size_t k = l.faces.size() / 8; k-- > 0;) l.faces.push_back(l.faces[rng() % l.faces.size()]);
      std::shuffle(l.faces.begin(), l.faces.end(), rng);
    }
    SCOPED_TRACE("round " + std::to_string(round));
    Mesh want = with_vertices(l.vertices), got = with_vertices(l.vertices);
    // Edges found by turning about a vertex, in the table alone, and both (vertices crossing
    // a limit of 2 as the faces come).
    const std::uint32_t limits[] = {detail::FaceAdder::kWalkLimit, 0, 2};
    detail::FaceAdder adder(got, limits[(round / 2) % 3]);
    for (std::size_t f = 0; f < l.faces.size(); ++f) {
      std::vector<Mesh::VertexHandle> h;
      for (std::uint32_t v : l.faces[f]) h.emplace_back(int(v));
      const bool w = want.add_face(h).is_valid();
      ASSERT_EQ(adder.add_face(h.data(), h.size()).is_valid(), w) << "face " << f;
      ++(w ? taken : refused);
    }
    expect_same(want, got);
    for (std::uint32_t a = 0; a < l.vertices; ++a)
      for (std::uint32_t b = 0; b < l.vertices; ++b)
        if (a != b) {
          ASSERT_EQ(adder.find_halfedge(Mesh::VertexHandle(int(a)), Mesh::VertexHandle(int(b))),
                    want.find_halfedge(Mesh::VertexHandle(int(a)), Mesh::VertexHandle(int(b))));
        }
    if (HasFailure()) return;
  }
  EXPECT_GT(taken, 10000u);
  EXPECT_GT(refused, 10000u);
}

// A FaceAdder made on a mesh that already has faces finds their edges (vertices already past its
// limit tabled at once), and goes on from there as add_face does.
TEST(FaceAdder, carriesOnFromTheFacesAMeshHas) {
  const FaceList l = shuffled(faces_of(make_surface({Surface::torus, 8}).mesh), 5);
  auto handles = [&](std::size_t f) {
    std::vector<Mesh::VertexHandle> h;
    for (std::uint32_t v : l.faces[f]) h.emplace_back(int(v));
    return h;
  };
  Mesh got = with_vertices(l.vertices);
  const std::size_t half = l.faces.size() / 2;
  for (std::size_t f = 0; f < half; ++f) ASSERT_TRUE(got.add_face(handles(f)).is_valid());
  for (const std::uint32_t limit : {detail::FaceAdder::kWalkLimit, 0u, 3u}) {
    SCOPED_TRACE("limit " + std::to_string(limit));
    Mesh m = got;
    detail::FaceAdder adder(m, limit);
    for (std::size_t f = half; f < l.faces.size(); ++f) {
      const auto h = handles(f);
      ASSERT_TRUE(adder.add_face(h.data(), h.size()).is_valid());
    }
    expect_same(one_by_one(l), m);
    const Mesh want = one_by_one(l);
    for (const auto a : want.vertices())
      for (const auto b : want.vertices())
        if (a != b) {
          ASSERT_EQ(adder.find_halfedge(a, b), want.find_halfedge(a, b));
        }
  }
}

// The teapot's handle meets its body at one vertex: the loader's list is not clean, and its
// copies are made one face at a time.
TEST(BulkBuild, theTeapotsListIsRefused) {
  const LoadedMesh t = teapot_mesh(4);
  ASSERT_GT(t.report.faces_split_off, 0u);
  FaceList l;
  l.vertices = t.file_vertex_count;
  for (std::size_t f = 0; f + 1 < t.face_start.size(); ++f) {
    std::vector<std::uint32_t> face;
    for (std::uint32_t c = t.face_start[f]; c < t.face_start[f + 1]; ++c)
      face.push_back(t.file_vertex[t.corner_vertex[c]]);
    l.faces.push_back(face);
  }
  Mesh m;
  EXPECT_FALSE(at_once(l, m));
}

}  // namespace
}  // namespace meshlit
