// Inspection (issue 11, docs/inspection.md): the measures of meshlit::mesh_info (components,
// boundary loops, area, signed volume, Euler characteristic, genus) and --orient
// (meshio/orient.hpp). Every expected value is worked out by hand or computed here in long
// double from the file's own numbers, never with meshlit's helpers.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "meshio/diagnostics.hpp"
#include "meshio/generators.hpp"
#include "meshio/info.hpp"
#include "meshio/orient.hpp"
#include "meshio/read.hpp"

namespace {

using meshlit::LoadedMesh;
using meshlit::MeshInfo;
using Points = std::vector<std::array<double, 3>>;
using Faces = std::vector<std::vector<int>>;

std::string data(const std::string& name) {
  return std::string(MESHLIT_TEST_DATA) + "/" + name;
}
std::string sample(const std::string& name) {
  return std::string(MESHLIT_SAMPLE_DATA) + "/meshes/" + name;
}

MeshInfo info_of(const Points& p, const Faces& f) {
  return meshlit::mesh_info(meshlit::mesh_from_polygons(p, f, "test"));
}

// A box [o, o + s]^3, its quads wound outward (counter-clockwise seen from outside).
void add_cube(Points& p, Faces& f, double s, double ox = 0, double oy = 0, double oz = 0) {
  const int b = int(p.size());
  for (int i = 0; i < 8; ++i)
    p.push_back({ox + s * (i & 1), oy + s * ((i >> 1) & 1), oz + s * ((i >> 2) & 1)});
  const Faces q = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (auto face : q) {
    for (int& i : face) i += b;
    f.push_back(face);
  }
}

// An n x n grid of unit quads in z = 0, wound counter-clockwise seen from +z, without the
// cells listed (as i + n * j).
void add_grid(Points& p, Faces& f, int n, const std::vector<int>& holes = {}) {
  const int b = int(p.size());
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) p.push_back({double(i), double(j), 0});
  auto v = [&](int i, int j) { return b + i + (n + 1) * j; };
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i)
      if (std::find(holes.begin(), holes.end(), i + n * j) == holes.end())
        f.push_back({v(i, j), v(i + 1, j), v(i + 1, j + 1), v(i, j + 1)});
}

// The long double area (sum of |N| / 2, N = sum of p_i x p_i+1) and signed volume (sum of
// p0 . (pi x pi+1) / 6 over fan triangles, about the origin) of polygons.
struct Exact {
  long double area = 0, volume = 0;
};
Exact exact(const Points& p, const Faces& faces) {
  Exact e;
  for (const auto& f : faces) {
    long double n[3] = {0, 0, 0};
    for (std::size_t i = 0; i < f.size(); ++i) {
      const auto& a = p[f[i]];
      const auto& b = p[f[(i + 1) % f.size()]];
      n[0] += (long double)a[1] * b[2] - (long double)a[2] * b[1];
      n[1] += (long double)a[2] * b[0] - (long double)a[0] * b[2];
      n[2] += (long double)a[0] * b[1] - (long double)a[1] * b[0];
    }
    e.area += std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]) / 2;
    const auto& a = p[f[0]];
    for (std::size_t i = 1; i + 1 < f.size(); ++i) {
      const auto& b = p[f[i]];
      const auto& c = p[f[i + 1]];
      e.volume += ((long double)a[0] * ((long double)b[1] * c[2] - (long double)b[2] * c[1]) +
                   (long double)a[1] * ((long double)b[2] * c[0] - (long double)b[0] * c[2]) +
                   (long double)a[2] * ((long double)b[0] * c[1] - (long double)b[1] * c[0])) /
                  6;
    }
  }
  return e;
}

// A small OBJ reader of its own (v and f lines, 1-based, no negative indices).
void read_obj(const std::string& path, Points& p, Faces& f) {
  std::ifstream in(path);
  ASSERT_TRUE(in) << path;
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream s(line);
    std::string tag;
    s >> tag;
    if (tag == "v") {
      std::array<double, 3> v;
      s >> v[0] >> v[1] >> v[2];
      p.push_back(v);
    } else if (tag == "f") {
      std::vector<int> face;
      std::string w;
      while (s >> w) face.push_back(std::stoi(w) - 1);  // "7//7" reads as 7
      f.push_back(face);
    }
  }
}

TEST(Measures, cube) {
  for (double offset : {0.0, 1e6}) {
    Points p;
    Faces f;
    const double s = 1.5;
    add_cube(p, f, s, offset, -offset, offset);
    const MeshInfo i = info_of(p, f);
    EXPECT_EQ(i.used_vertices, 8u);
    EXPECT_EQ(i.edges, 12u);
    EXPECT_EQ(i.faces, 6u);
    EXPECT_EQ(i.euler_characteristic(), 2);
    ASSERT_TRUE(i.genus);
    EXPECT_EQ(*i.genus, 0);
    EXPECT_EQ(i.components.size(), 1u);
    EXPECT_EQ(i.boundary_loops, 0u);
    EXPECT_DOUBLE_EQ(i.area, 6 * s * s);
    ASSERT_TRUE(i.volume);
    // exact at the origin; 1e6 away the centroid keeps it to a few ulps of 1e6-sized numbers
    EXPECT_NEAR(*i.volume, s * s * s, offset ? 1e-9 : 0) << offset;
  }
}

TEST(Measures, insideOutCubeHasNegativeVolume) {
  Points p;
  Faces f;
  add_cube(p, f, 2);
  for (auto& face : f) std::reverse(face.begin(), face.end());
  const MeshInfo i = info_of(p, f);
  ASSERT_TRUE(i.volume);
  EXPECT_DOUBLE_EQ(*i.volume, -8);
  ASSERT_TRUE(i.genus);
  EXPECT_EQ(*i.genus, 0);
}

TEST(Measures, icosphereAgainstTheExactPolyhedron) {
  Points p;
  Faces f;
  read_obj(sample("icosphere.obj"), p, f);
  const Exact e = exact(p, f);
  const MeshInfo i = meshlit::mesh_info(meshlit::read_mesh_file(sample("icosphere.obj")));
  EXPECT_EQ(i.used_vertices, 162u);
  EXPECT_EQ(i.faces, 320u);
  EXPECT_EQ(i.edges, 480u);
  EXPECT_EQ(i.euler_characteristic(), 2);
  ASSERT_TRUE(i.genus);
  EXPECT_EQ(*i.genus, 0);
  EXPECT_NEAR(i.area, double(e.area), 1e-14 * double(e.area));
  ASSERT_TRUE(i.volume);
  EXPECT_NEAR(*i.volume, double(e.volume), 1e-14 * double(e.volume));
  // and it is a little less than the unit sphere it is inscribed in
  EXPECT_LT(*i.volume, 4 * M_PI / 3);
  EXPECT_GT(*i.volume, 0.95 * 4 * M_PI / 3);
}

// 3e7 from the origin a product of coordinates is 1e22 and its rounding dwarfs the volume of
// 4: the measures must work relative to the component. Expected: the same polyhedron in long
// double, the offset taken off exactly.
TEST(Measures, icosphereFarFromTheOrigin) {
  Points p;
  Faces f;
  read_obj(sample("icosphere.obj"), p, f);
  const double o[3] = {1e7, -2e7, 3e7};
  Points moved = p, back = p;
  for (std::size_t v = 0; v < p.size(); ++v)
    for (int k = 0; k < 3; ++k) {
      moved[v][k] = p[v][k] + o[k];
      back[v][k] = double((long double)moved[v][k] - o[k]);  // exact in long double and double
    }
  const Exact e = exact(back, f);
  const MeshInfo i = info_of(moved, f);
  ASSERT_TRUE(i.volume);
  EXPECT_NEAR(*i.volume, double(e.volume), 1e-12 * double(e.volume));
  EXPECT_NEAR(i.area, double(e.area), 1e-12 * double(e.area));
}

// A torus of n x m quads: V = nm, E = 2nm, F = nm.
TEST(Measures, torusHasGenusOne) {
  Points p;
  Faces f;
  const int n = 12, m = 6;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < m; ++j) {
      const double u = 2 * M_PI * i / n, v = 2 * M_PI * j / m;
      p.push_back({(2 + std::cos(v)) * std::cos(u), (2 + std::cos(v)) * std::sin(u), std::sin(v)});
    }
  auto id = [&](int i, int j) { return (i % n) * m + (j % m); };
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < m; ++j) f.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)});
  const MeshInfo i = info_of(p, f);
  EXPECT_EQ(i.euler_characteristic(), 0);
  ASSERT_TRUE(i.genus);
  EXPECT_EQ(*i.genus, 1);
  const Exact e = exact(p, f);
  ASSERT_TRUE(i.volume);
  EXPECT_GT(*i.volume, 0);  // (u, v) as above winds it outward
  EXPECT_NEAR(*i.volume, double(e.volume), 1e-13 * double(e.volume));
}

TEST(Measures, generatedAndSampleToriHaveGenusOne) {
  meshlit::SurfaceOptions o;
  o.surface = meshlit::Surface::torus;
  o.resolution = 16;
  const meshlit::Mesh t = meshlit::make_surface(o).mesh;
  Points p;
  Faces f;
  for (const auto& v : t.vertices()) p.push_back({t.point(v)[0], t.point(v)[1], t.point(v)[2]});
  for (const auto& face : t.faces()) {
    f.emplace_back();
    for (const auto& v : face.vertices()) f.back().push_back(v.idx());
  }
  MeshInfo i = info_of(p, f);
  ASSERT_TRUE(i.genus);
  EXPECT_EQ(*i.genus, 1);
  i = meshlit::mesh_info(meshlit::read_mesh_file(sample("quadtorus.obj")));
  ASSERT_TRUE(i.genus);
  EXPECT_EQ(*i.genus, 1);
  EXPECT_EQ(i.euler_characteristic(), 0);
}

TEST(Measures, genusTwoSlab) {
  const MeshInfo i = meshlit::mesh_info(meshlit::read_mesh_file(data("ok_genus2.obj")));
  EXPECT_EQ(i.used_vertices, 48u);
  EXPECT_EQ(i.edges, 100u);
  EXPECT_EQ(i.faces, 50u);
  EXPECT_EQ(i.euler_characteristic(), -2);
  ASSERT_TRUE(i.genus);
  EXPECT_EQ(*i.genus, 2);
  ASSERT_TRUE(i.volume);
  EXPECT_DOUBLE_EQ(*i.volume, 13);  // 13 unit cells, 1 thick
  EXPECT_DOUBLE_EQ(i.area, 50);     // 2 * 13 + 16 outer + 8 tunnel walls
}

// A disk with k holes has k + 1 boundary loops and V - E + F = 1 - k.
TEST(Measures, gridWithHoles) {
  Points p;
  Faces f;
  const int n = 7;
  add_grid(p, f, n, {1 + n * 1, 3 + n * 1, 5 + n * 1, 1 + n * 4, 4 + n * 5});
  const MeshInfo i = info_of(p, f);
  EXPECT_EQ(i.components.size(), 1u);
  EXPECT_EQ(i.boundary_loops, 5u + 1);
  EXPECT_EQ(i.components[0].boundary_loops, 5u + 1);
  EXPECT_EQ(i.euler_characteristic(), 1 - 5);
  EXPECT_DOUBLE_EQ(i.area, n * n - 5);
  EXPECT_FALSE(i.volume);
  EXPECT_FALSE(i.genus);
  EXPECT_EQ(i.non_manifold_vertices, 0u);
}

// Loops are walked through the faces' fans, keeping the faces on one side: where two holes
// touch at a corner, the vertex has two fans (the two cells between the holes), each holding
// one edge of either hole, so the walk goes from one hole into the other: one loop (the
// surface with the vertex split in two has one hole there). Two triangles meeting at a vertex
// are the other way round: each fan holds both edges of its own triangle, two loops.
TEST(Measures, loopsThroughABowtieVertexFollowTheFans) {
  Points p;
  Faces f;
  const int n = 6;
  add_grid(p, f, n, {1 + n * 1, 2 + n * 2, 3 + n * 3, 4 + n * 1});  // a diagonal of three
  MeshInfo i = info_of(p, f);
  EXPECT_EQ(i.non_manifold_vertices, 2u);
  EXPECT_EQ(i.boundary_loops, 3u);  // the outer one, the diagonal, the lone hole
  i = meshlit::mesh_info(meshlit::read_mesh_file(data("ok_bowtie.obj")));
  EXPECT_EQ(i.components.size(), 2u);
  EXPECT_EQ(i.boundary_loops, 2u);
}

TEST(Measures, threeComponents) {
  Points p;
  Faces f;
  add_cube(p, f, 1);                      // closed, volume 1
  add_cube(p, f, 2, 10, 0, 0);            // closed, volume 8
  for (auto it = f.end() - 6; it != f.end(); ++it) std::reverse(it->begin(), it->end());
  add_grid(p, f, 2);                      // open, 4 quads
  const MeshInfo i = info_of(p, f);
  ASSERT_EQ(i.components.size(), 3u);
  EXPECT_EQ(i.components[0].first_face, 0u);
  EXPECT_EQ(i.components[1].first_face, 6u);
  EXPECT_EQ(i.components[2].first_face, 12u);
  EXPECT_EQ(i.components[2].faces, 4u);
  ASSERT_TRUE(i.components[0].volume);
  EXPECT_DOUBLE_EQ(*i.components[0].volume, 1);
  ASSERT_TRUE(i.components[1].volume);
  EXPECT_DOUBLE_EQ(*i.components[1].volume, -8);  // wound inside out
  EXPECT_FALSE(i.components[2].volume);
  EXPECT_FALSE(i.volume);  // one component is open
  EXPECT_TRUE(i.components[0].closed());
  EXPECT_FALSE(i.components[2].closed());
  EXPECT_EQ(i.components[2].boundary_loops, 1u);
  EXPECT_EQ(i.boundary_loops, 1u);
  EXPECT_EQ(i.components[2].euler_characteristic(), 1);
  EXPECT_DOUBLE_EQ(i.area, 6 + 24 + 4);
  EXPECT_EQ(i.euler_characteristic(), 2 + 2 + 1);
  EXPECT_FALSE(i.genus);
}

// A hexagonal prism of two hexagons and six quads, against long double.
TEST(Measures, polygonPrism) {
  Points p;
  Faces f;
  const double h = 0.75, x0 = 100, y0 = -50, z0 = 3;
  for (int k = 0; k < 2; ++k)
    for (int i = 0; i < 6; ++i)
      p.push_back({x0 + std::cos(M_PI * i / 3), y0 + std::sin(M_PI * i / 3), z0 + h * k});
  f.push_back({5, 4, 3, 2, 1, 0});
  f.push_back({6, 7, 8, 9, 10, 11});
  for (int i = 0; i < 6; ++i) f.push_back({i, (i + 1) % 6, (i + 1) % 6 + 6, i + 6});
  const MeshInfo i = info_of(p, f);
  EXPECT_EQ(i.euler_characteristic(), 12 - 18 + 8);
  const Exact e = exact(p, f);
  EXPECT_NEAR(i.area, double(e.area), 1e-13);
  ASSERT_TRUE(i.volume);
  EXPECT_NEAR(*i.volume, double(e.volume), 1e-10);  // e is about the origin, 100 away
  EXPECT_NEAR(*i.volume, 3 * std::sqrt(3.0) / 2 * h, 1e-12);
  EXPECT_NEAR(i.area, 2 * 3 * std::sqrt(3.0) / 2 + 6 * h, 1e-12);
}

// A non-manifold edge (three faces) makes no genus; a consistently wound closed shape with a
// flipped face makes no volume.
TEST(Measures, noVolumeOrGenusWithoutAConsistentClosedManifold) {
  Points p;
  Faces f;
  add_cube(p, f, 1);
  std::reverse(f[0].begin(), f[0].end());
  MeshInfo i = info_of(p, f);
  EXPECT_TRUE(i.closed());
  EXPECT_FALSE(i.volume);
  EXPECT_FALSE(i.genus);
  EXPECT_FALSE(i.components[0].winding_consistent());
  i = meshlit::mesh_info(meshlit::read_mesh_file(data("fix_nonmanifold_edge.obj")));
  EXPECT_FALSE(i.genus);
  EXPECT_EQ(i.components.size(), 1u);
}

// ---------------------------------------------------------------- --orient

LoadedMesh oriented(const Points& p, const Faces& f) {
  LoadedMesh m = meshlit::mesh_from_polygons(p, f, "test");
  meshlit::orient_mesh(m);
  return m;
}

// The box 1 x 2 x 4 with its +z and +x faces reversed: OpenMesh needed 5 copies for it.
// Oriented, it is the file's 8 vertices again, no copy, closed, consistent, volume +8.
TEST(Orient, inconsistentCubeNeedsNoCopies) {
  LoadedMesh m = meshlit::read_mesh_file(data("fix_cube_inconsistent_winding.obj"));
  ASSERT_GT(m.report.vertices_duplicated, 0u);
  meshlit::orient_mesh(m);
  EXPECT_EQ(m.mesh.n_vertices(), 8u);
  EXPECT_EQ(m.file_vertex_count, 8u);
  EXPECT_EQ(m.report.vertices_duplicated, 0u);
  EXPECT_EQ(m.report.faces_split_off, 0u);
  EXPECT_EQ(m.report.faces_flipped, 2u);
  EXPECT_EQ(m.report.components_flipped, 1u);
  for (const std::string& s : m.report.messages)
    EXPECT_EQ(s.find("would make a complex"), std::string::npos) << s;
  EXPECT_EQ(m.report.messages.back(),
            "--orient: 2 faces flipped in 1 of 1 components (closed ones face outward, open ones "
            "keep the winding of the larger area)");
  const MeshInfo i = meshlit::mesh_info(m);
  EXPECT_TRUE(i.closed());
  EXPECT_TRUE(i.winding_consistent());
  ASSERT_TRUE(i.volume);
  EXPECT_DOUBLE_EQ(*i.volume, 1 * 2 * 4);
  EXPECT_EQ(m.file_face, (std::vector<std::uint32_t>{0, 1, 2, 3, 4, 5}));
  // the flipped faces keep their first vertex: line 14's f 5 7 8 6 is now 5 6 8 7
  std::vector<int> f1;
  for (auto v : m.mesh.fv_range(m.mesh.face_handle(1))) f1.push_back(v.idx());
  EXPECT_EQ(f1, (std::vector<int>{4, 5, 7, 6}));
}

TEST(Orient, insideOutCubeIsFlippedEntirely) {
  Points p;
  Faces f;
  add_cube(p, f, 1.25, 1e6, 0, 0);
  for (auto& face : f) std::reverse(face.begin(), face.end());
  const LoadedMesh m = oriented(p, f);
  EXPECT_EQ(m.report.faces_flipped, 6u);
  const MeshInfo i = meshlit::mesh_info(m);
  ASSERT_TRUE(i.volume);
  EXPECT_NEAR(*i.volume, 1.25 * 1.25 * 1.25, 1e-9);
}

TEST(Orient, outwardCubeIsLeftAlone) {
  Points p;
  Faces f;
  add_cube(p, f, 1);
  const LoadedMesh m = oriented(p, f);
  EXPECT_EQ(m.report.faces_flipped, 0u);
  EXPECT_FALSE(m.report.changed());
}

// An open grid keeps the winding of the larger area, whichever the first face has.
TEST(Orient, openGridKeepsTheLargerArea) {
  for (int flipped : {3, 10}) {
    Points p;
    Faces f;
    add_grid(p, f, 4);
    for (int k = 0; k < flipped; ++k) std::reverse(f[k].begin(), f[k].end());
    const LoadedMesh m = oriented(p, f);
    EXPECT_EQ(m.report.faces_flipped, std::size_t(flipped == 3 ? 3 : 6)) << flipped;
    const MeshInfo i = meshlit::mesh_info(m);
    EXPECT_TRUE(i.winding_consistent());
    EXPECT_EQ(m.mesh.n_vertices(), 25u);
    // the majority's normal: +z with 3 reversed, -z with 10
    const auto h = m.mesh.halfedge_handle(m.mesh.face_handle(15));
    const auto a = m.mesh.point(m.mesh.from_vertex_handle(h));
    const auto b = m.mesh.point(m.mesh.to_vertex_handle(h));
    const auto c = m.mesh.point(m.mesh.to_vertex_handle(m.mesh.next_halfedge_handle(h)));
    const double nz = ((b - a) % (c - b))[2];
    EXPECT_EQ(nz > 0, flipped == 3) << flipped;
  }
}

// Three quads on one edge, the third wound against the first two: the edge stops the fill,
// so the third is a component of its own and keeps its winding; the edge is reported.
TEST(Orient, nonManifoldEdgeStopsTheFill) {
  const Points p = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}, {0, -1, 0}, {1, -1, 0},
                    {0, 0, 1}, {1, 0, 1}, {0, 1, 1}, {1, 1, 1}};
  //    a fin +y, a fin -y (consistent with it), a fin +z, and a quad beyond the +z fin
  const Faces f = {{0, 1, 3, 2}, {1, 0, 4, 5}, {0, 1, 7, 6}, {6, 7, 9, 8}};
  const LoadedMesh m = oriented(p, f);
  EXPECT_EQ(m.report.orient_stopping_edges, 1u);
  EXPECT_EQ(m.report.faces_flipped, 0u);
  bool said = false;
  for (const std::string& s : m.report.messages)
    said |= s == "--orient: the non-manifold edge 0-1 (three faces or more) stops the flood fill";
  EXPECT_TRUE(said);
  EXPECT_NE(std::find(m.report.messages.begin(), m.report.messages.end(),
                      "--orient: 0 faces flipped in 0 of 3 components (closed ones face outward, "
                      "open ones keep the winding of the larger area)"),
            m.report.messages.end());
}

// A Moebius strip cannot be wound consistently: one edge stays flipped, and it says so.
TEST(Orient, moebiusStripIsReported) {
  Points p;
  Faces f;
  const int n = 8;
  for (int i = 0; i < n; ++i) {
    const double u = 2 * M_PI * i / n;
    for (double w : {-0.3, 0.3})
      p.push_back({(1 + w * std::cos(u / 2)) * std::cos(u), (1 + w * std::cos(u / 2)) * std::sin(u),
                   w * std::sin(u / 2)});
  }
  for (int i = 0; i < n - 1; ++i) f.push_back({2 * i, 2 * i + 2, 2 * i + 3, 2 * i + 1});
  f.push_back({2 * (n - 1), 1, 0, 2 * (n - 1) + 1});  // the half twist joins across
  const LoadedMesh m = oriented(p, f);
  EXPECT_NE(m.report.messages.back().find("1 edges stay flipped"), std::string::npos)
      << m.report.messages.back();
  EXPECT_EQ(meshlit::mesh_info(m).flipped_edges, 1u);
}

}  // namespace

// The Diagnostics panel's rows (meshio/diagnostics.hpp): each count is meshlit-info's figure
// and lists that many instances, each where the fault is.
namespace {
const meshlit::Diagnostic& row(const std::vector<meshlit::Diagnostic>& d, const std::string& kind) {
  for (const meshlit::Diagnostic& r : d)
    if (r.kind == kind) return r;
  ADD_FAILURE() << "no row " << kind;
  static const meshlit::Diagnostic none;
  return none;
}
}  // namespace

TEST(Diagnostics, gridHolesAreLoopsFramedWhereTheyAre) {
  Points p;
  Faces f;
  const int n = 7;
  add_grid(p, f, n, {1 + n * 1, 4 + n * 5});  // cells (1, 1) and (4, 5)
  const auto d = meshlit::diagnose(meshlit::mesh_from_polygons(p, f, "test"));
  const meshlit::Diagnostic& loops = row(d, "boundary loops");
  ASSERT_EQ(loops.count, 3u);
  ASSERT_EQ(loops.instances.size(), 3u);
  std::vector<std::size_t> edges;
  int holes_found = 0;
  for (const meshlit::FaultInstance& i : loops.instances) {
    edges.push_back(i.edges.size());
    // Each loop's box is where the grid says: the unit cells left out, the whole grid.
    if (i.edges.size() == 4) {
      EXPECT_TRUE(i.lo == meshlit::Vec3d(1, 1, 0) || i.lo == meshlit::Vec3d(4, 5, 0)) << i.label;
      EXPECT_EQ(i.hi - i.lo, meshlit::Vec3d(1, 1, 0)) << i.label;
      ++holes_found;
    } else {
      EXPECT_EQ(i.lo, meshlit::Vec3d(0, 0, 0));
      EXPECT_EQ(i.hi, meshlit::Vec3d(n, n, 0));
    }
  }
  std::sort(edges.begin(), edges.end());
  EXPECT_EQ(edges, (std::vector<std::size_t>{4, 4, std::size_t(4 * n)}));
  EXPECT_EQ(holes_found, 2);
  EXPECT_EQ(row(d, "non-manifold edges").count, 0u);
  EXPECT_EQ(row(d, "components").count, 1u);
  EXPECT_TRUE(row(d, "components").instances[0].box);
}

TEST(Diagnostics, finEdgeAndFlippedEdgesNameTheFilesVertices) {
  // Three triangles on the edge of vertices 0 and 1 (file indices): one non-manifold edge.
  const Points p = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}};
  const Faces f = {{0, 1, 2}, {1, 0, 3}, {0, 1, 4}};
  auto d = meshlit::diagnose(meshlit::mesh_from_polygons(p, f, "fin"));
  const meshlit::Diagnostic& nm = row(d, "non-manifold edges");
  ASSERT_EQ(nm.instances.size(), 1u);
  EXPECT_EQ(nm.instances[0].label, "edge 0-1");
  EXPECT_EQ(nm.instances[0].edges,
            (std::vector<std::pair<std::uint32_t, std::uint32_t>>{{0, 1}}));
  EXPECT_EQ(nm.instances[0].lo, meshlit::Vec3d(0, 0, 0));
  EXPECT_EQ(nm.instances[0].hi, meshlit::Vec3d(1, 0, 0));
  d = meshlit::diagnose(meshlit::read_mesh_file(data("fix_cube_inconsistent_winding.obj")));
  EXPECT_EQ(row(d, "flipped edges").count, 6u);
  ASSERT_EQ(row(d, "flipped edges").instances.size(), 6u);
  // The two reversed faces (+z: 5 7 8 6, +x: 2 6 8 4, 1-based) meet the others at 6 edges:
  // each flipped edge has an end on one of those faces' corners.
  for (const auto& i : row(d, "flipped edges").instances) {
    const auto [a, b] = i.edges[0];
    auto on_plus_z = [](std::uint32_t v) { return v >= 4; };
    auto on_plus_x = [](std::uint32_t v) { return v % 2 == 1; };
    EXPECT_TRUE((on_plus_z(a) && on_plus_z(b)) || (on_plus_x(a) && on_plus_x(b))) << i.label;
  }
}

// Over every test and sample mesh: a row lists as many instances as it counts, and the
// loops' edges add up to meshlit-info's boundary edges.
TEST(Diagnostics, everyRowListsWhatItCounts) {
  namespace fs = std::filesystem;
  int files = 0;
  for (const std::string& dir : {std::string(MESHLIT_TEST_DATA),
                                 std::string(MESHLIT_SAMPLE_DATA) + "/meshes"})
    for (const auto& e : fs::directory_iterator(dir)) {
      const std::string name = e.path().filename().string();
      if (name.rfind("bad_", 0) == 0 || e.path().extension() == ".json" ||
          e.path().extension() == ".mtl" || !e.is_regular_file())
        continue;
      LoadedMesh m;
      try {
        m = meshlit::read_mesh_file(e.path().string());
      } catch (const std::exception&) {
        continue;  // not a mesh this test is about
      }
      ++files;
      const MeshInfo info = meshlit::mesh_info(m);
      const auto d = meshlit::diagnose(m);
      for (const meshlit::Diagnostic& r : d)
        EXPECT_EQ(r.instances.size(), std::min(r.count, meshlit::Diagnostic::kMaxInstances))
            << name << ": " << r.kind;
      std::size_t edges = 0;
      for (const auto& i : row(d, "boundary loops").instances) edges += i.edges.size();
      EXPECT_EQ(edges, info.boundary_edges) << name;
      EXPECT_EQ(row(d, "isolated vertices").count, info.isolated_vertices) << name;
    }
  EXPECT_GT(files, 20);
}
