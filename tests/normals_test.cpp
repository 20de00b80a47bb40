// Face and vertex normals on hard cases, against exact normals: by hand where the case is
// simple, else computed in long double from the very double coordinates the code sees.

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <functional>
#include <map>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <OpenMesh/Core/Mesh/PolyMesh_ArrayKernelT.hh>

#include "meshio/generators.hpp"
#include "meshio/normals.hpp"
#include "meshio/read.hpp"

using namespace meshlit;

namespace {

using LVec = std::array<long double, 3>;

LVec lsub(const Vec3d& a, const Vec3d& b) {
  return {(long double)a[0] - b[0], (long double)a[1] - b[1], (long double)a[2] - b[2]};
}
LVec lcross(const LVec& a, const LVec& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
long double lsq(const LVec& a) {
  return a[0] * a[0] + a[1] * a[1] + a[2] * a[2];
}

// Twice the vector area of triangle abc in long double, from its two shortest edges (the
// well-conditioned pair): the reference the double code is measured against.
LVec ref_triangle(const Vec3d& a, const Vec3d& b, const Vec3d& c) {
  const LVec ab = lsub(b, a), bc = lsub(c, b), ca = lsub(a, c);
  const long double lab = lsq(ab), lbc = lsq(bc), lca = lsq(ca);
  auto neg = [](LVec v) { return LVec{-v[0], -v[1], -v[2]}; };
  if (lbc >= lab && lbc >= lca) return lcross(ab, neg(ca));
  if (lca >= lab) return lcross(bc, neg(ab));
  return lcross(ca, neg(bc));
}

// Newell's N (sum of the fan) in long double; `cross` restricts it to the first triangle.
Vec3d ref_unit(const std::vector<Vec3d>& p, bool cross = false) {
  LVec n{0, 0, 0};
  const std::size_t m = cross ? 3 : p.size();
  for (std::size_t i = 1; i + 1 < m; ++i) {
    const LVec t = ref_triangle(p[0], p[i], p[i + 1]);
    for (int k = 0; k < 3; ++k) n[k] += t[k];
  }
  long double big = std::max({std::fabs(n[0]), std::fabs(n[1]), std::fabs(n[2])});
  if (big == 0) return Vec3d(0);
  for (auto& x : n) x /= big;
  const long double len = std::sqrt(lsq(n));
  return Vec3d(double(n[0] / len), double(n[1] / len), double(n[2] / len));
}

bool finite(const Vec3d& v) {
  return std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]);
}
bool finite(const Vec3f& v) {
  return std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]);
}

// A rotation that takes the hand-made cases (mostly in the xy plane) to a generic attitude.
Vec3d rotate(const Vec3d& p) {
  const double a = 0.7, b = 1.1;
  const Vec3d q(p[0], p[1] * std::cos(a) - p[2] * std::sin(a),
                p[1] * std::sin(a) + p[2] * std::cos(a));
  return Vec3d(q[0] * std::cos(b) + q[2] * std::sin(b), q[1],
               -q[0] * std::sin(b) + q[2] * std::cos(b));
}

struct PolygonCase {
  std::string name;
  std::vector<Vec3d> points;
  Vec3d exact;          // unit Newell normal of the untransformed case, by hand
  double bound_double;  // radians, for the double path after any transform; the float
                        // path is held to 3e-7 (a few float epsilons)
};

std::vector<PolygonCase> polygon_cases() {
  const double s = 1e-6;
  std::vector<Vec3d> star;
  for (int i = 0; i < 10; ++i) {
    const double r = (i % 2 ? 0.4 : 1.0) * (1 + s * std::sin(7.0 * i));
    star.emplace_back(r * std::cos(i * M_PI / 5), r * std::sin(i * M_PI / 5), 0);
  }
  const double h = 0.2;
  const double len = std::sqrt(2 * h * h + 4);
  return {
      {"needleTriangle", {{0, 0, 0}, {1, 0, 0}, {1, 1e-7, 0}}, {0, 0, 1}, 1e-13},
      // every corner of a cap is near 0 or 180 degrees: eps / thinness is all double can do
      {"capTriangle", {{0, 0, 0}, {1, 0, 0}, {0.5, 1e-7, 0}}, {0, 0, 1}, 1e-9},
      {"nearlyCollinearQuad", {{0, 0, 0}, {1, -1e-9, 0}, {2, 0, 0}, {1, 1, 0}}, {0, 0, 1}, 1e-13},
      {"nonPlanarQuad",
       {{0, 0, 0}, {1, 0, 0}, {1, 1, h}, {0, 1, 0}},
       {-h / len, -h / len, 2 / len},
       1e-13},
      {"concaveFirstCornerReflex",
       {{0, 2, 0}, {0.5, 1, 0}, {0, 0, 0}, {2, 1, 0}},
       {0, 0, 1},
       1e-13},
      {"starPolygon", star, {0, 0, 1}, 1e-13},
      {"courseExample", {{6, 1, 4}, {7, 0, 9}, {1, 1, 2}}, Vec3d(2, -23, -5).normalized(), 1e-13},
  };
}

struct Transform {
  std::string name;
  std::function<Vec3d(const Vec3d&)> apply;
};

std::vector<Transform> transforms() {
  std::vector<Transform> t = {{"asGiven", [](const Vec3d& p) { return p; }},
                              {"rotated", [](const Vec3d& p) { return rotate(p); }}};
  for (double d : {1e3, 1e4, 1e5, 1e6, 1e7})
    t.push_back({"translated" + std::to_string(int(std::log10(d))),
                 [d](const Vec3d& p) { return rotate(p) + Vec3d(d, -0.5 * d, 0.25 * d); }});
  // 1e+-30 is out of float's range squared; 1e+-200 out of double's.
  for (double k : {1e-30, 1e30, 1e-200, 1e200})
    t.push_back({"scaled" + std::to_string(int(std::log10(k))),
                 [k](const Vec3d& p) { return rotate(p) * k; }});
  return t;
}

// The angle between two normals; a zero vector is as far from anything as can be (4 > pi),
// so a normal lost to underflow cannot pass for a correct one.
double angle(const Vec3d& a, const Vec3d& b) {
  if (a.sqrnorm() == 0 || b.sqrnorm() == 0) return 4;
  return angle_between(a, b);
}

Mesh mesh_of(const std::vector<Vec3d>& pts, const std::vector<std::vector<int>>& faces) {
  Mesh m;
  for (const Vec3d& p : pts) m.add_vertex(p);
  for (const auto& f : faces) {
    std::vector<Mesh::VertexHandle> h;
    for (int i : f) h.emplace_back(i);
    EXPECT_TRUE(m.add_face(h).is_valid());
  }
  return m;
}

template <class T>
Normals<T> normals_of(const Mesh& m, VertexWeighting w,
                      FaceNormalMethod f = FaceNormalMethod::newell, double crease = 180) {
  const FaceTable t = face_table(m, crease < 180);
  Normals<T> n;
  compute_normals(t, NormalOptions{f, w, crease}, n);
  return n;
}

}  // namespace

TEST(FaceNormals, courseExampleGives2m23m5ByBothMethods) {
  const Vec3d p[3] = {{6, 1, 4}, {7, 0, 9}, {1, 1, 2}};
  // Both return N / s^2 with s = 5, the largest coordinate difference from p0.
  const Vec3d n = newell_normal(p, 3) * 25.0, c = cross_normal(p, 3) * 25.0;
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(n[k], Vec3d(2, -23, -5)[k], 1e-13);
    EXPECT_NEAR(c[k], Vec3d(2, -23, -5)[k], 1e-13);
  }
}

// Every hand-made polygon, under every transform: the Newell normal stays within the case's
// bound of the exact one, and nothing is NaN.
TEST(FaceNormals, hardPolygonsUnderTranslationAndScale) {
  for (const PolygonCase& c : polygon_cases()) {
    for (const Transform& t : transforms()) {
      SCOPED_TRACE(c.name + " " + t.name);
      std::vector<Vec3d> p;
      for (const Vec3d& q : c.points) p.push_back(t.apply(q));
      const Vec3d got = unit_or_zero(newell_normal(p.data(), p.size()));
      ASSERT_TRUE(finite(got));
      const Vec3d ref = ref_unit(p);
      EXPECT_LE(angle(got, ref), c.bound_double);
      // The same face in a mesh, with float arithmetic after the subtraction of p0.
      std::vector<std::vector<int>> face(1);
      for (int i = 0; i < int(p.size()); ++i) face[0].push_back(i);
      const auto nf = normals_of<float>(mesh_of(p, face), VertexWeighting::uniform);
      const Vec3d gf(nf.face[0][0], nf.face[0][1], nf.face[0][2]);
      ASSERT_TRUE(finite(gf));
      EXPECT_LE(angle(gf, ref), 3e-7);
      // And the reference itself is the hand-made normal, moved: the transform kept the case.
      if (t.name == "asGiven") {
        EXPECT_LE(angle(ref, c.exact), 1e-12);
      }
    }
  }
}

TEST(FaceNormals, concavePolygonFlipsCrossNotNewell) {
  const std::vector<Vec3d> p = {{0, 2, 0}, {0.5, 1, 0}, {0, 0, 0}, {2, 1, 0}};
  EXPECT_GT(unit_or_zero(newell_normal(p.data(), 4))[2], 0.999999);
  EXPECT_LT(unit_or_zero(cross_normal(p.data(), 4))[2], -0.999999);
}

TEST(FaceNormals, nonPlanarQuadCrossDependsOnStartNewellDoesNot) {
  const double h = 0.2;
  std::vector<Vec3d> p = {{0, 0, 0}, {1, 0, 0}, {1, 1, h}, {0, 1, 0}};
  const Vec3d newell0 = unit_or_zero(newell_normal(p.data(), 4));
  const Vec3d cross0 = unit_or_zero(cross_normal(p.data(), 4));
  std::rotate(p.begin(), p.begin() + 1, p.end());
  const Vec3d newell1 = unit_or_zero(newell_normal(p.data(), 4));
  const Vec3d cross1 = unit_or_zero(cross_normal(p.data(), 4));
  EXPECT_LE(angle(newell0, newell1), 1e-15);
  EXPECT_LE(angle(cross0, Vec3d(0, -h, 1).normalized()), 1e-15);  // by hand
  EXPECT_LE(angle(cross1, Vec3d(-h, -h, 1).normalized()), 1e-15);
  EXPECT_GT(angle(cross0, cross1), 0.1);
}

TEST(FaceNormals, cyclicShiftsAgreeAndReversalNegates) {
  const std::vector<Vec3d> base = {
      {0, 0, 0.1}, {1.3, 0.2, -0.05}, {1.7, 1.1, 0.2}, {0.6, 1.9, -0.1}, {-0.4, 1.0, 0.05}};
  const Vec3d n0 = unit_or_zero(newell_normal(base.data(), base.size()));
  for (std::size_t k = 0; k < base.size(); ++k) {
    std::vector<Vec3d> p = base;
    std::rotate(p.begin(), p.begin() + long(k), p.end());
    SCOPED_TRACE("shift " + std::to_string(k));
    EXPECT_LE(angle(unit_or_zero(newell_normal(p.data(), p.size())), n0), 1e-15);
    std::reverse(p.begin(), p.end());
    const Vec3d r = unit_or_zero(newell_normal(p.data(), p.size()));
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(r[i], -n0[i], 1e-15);
  }
  // A triangle's reversal is the exact negation, bit for bit.
  const Vec3d t[3] = {{0.1, 0.2, 0.3}, {1.7, -0.4, 0.9}, {0.3, 2.2, -1.1}};
  const Vec3d tr[3] = {t[0], t[2], t[1]};
  EXPECT_EQ(newell_normal(tr, 3), -newell_normal(t, 3));
}

TEST(FaceNormals, repeatedVertexPolygon) {
  const std::vector<Vec3d> p = {{0, 0, 0}, {1, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  EXPECT_LE(angle(unit_or_zero(newell_normal(p.data(), p.size())), Vec3d(0, 0, 1)), 1e-15);
  const Vec3d c = unit_or_zero(cross_normal(p.data(), p.size()));  // p1 = p2: no direction
  EXPECT_EQ(c, Vec3d(0));
}

TEST(FaceNormals, zeroAreaFaceIsZeroVector) {
  for (const auto& p : std::vector<std::vector<Vec3d>>{{{0, 0, 0}, {1, 1, 1}, {2, 2, 2}},
                                                       {{3, 3, 3}, {3, 3, 3}, {3, 3, 3}},
                                                       {{1e300, 0, 0}, {1e300, 0, 0}, {0, 0, 0}}}) {
    const Vec3d n = unit_or_zero(newell_normal(p.data(), p.size()));
    EXPECT_EQ(n, Vec3d(0));
  }
}

// ------------------------------------------------------------- vertex normals on meshes

namespace {

const VertexWeighting kAllWeights[] = {VertexWeighting::uniform, VertexWeighting::area,
                                       VertexWeighting::angle, VertexWeighting::max};

// Triangulated cube [-1,1]^3, each square split along one diagonal, outward.
Mesh triangulated_cube() {
  std::vector<Vec3d> p;
  for (int i = 0; i < 8; ++i) p.emplace_back(i & 1 ? 1 : -1, i & 2 ? 1 : -1, i & 4 ? 1 : -1);
  const int q[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                       {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  std::vector<std::vector<int>> f;
  for (auto& s : q) {
    f.push_back({s[0], s[1], s[2]});
    f.push_back({s[0], s[2], s[3]});
  }
  return mesh_of(p, f);
}

}  // namespace

TEST(VertexNormals, triangulatedCubeAngleWeightsGiveExactDiagonals) {
  // Also moved far away and scaled: the corners' normals must not change.
  for (const auto& [shift, scale] : std::vector<std::pair<double, double>>{
           {0, 1}, {1e3, 1}, {1e5, 1}, {1e7, 1}, {0, 1e-30}, {0, 1e30}}) {
    SCOPED_TRACE("shift " + std::to_string(shift) + " scale " + std::to_string(scale));
    Mesh m = triangulated_cube();
    for (auto v : m.vertices()) m.set_point(v, m.point(v) * scale + Vec3d(shift, -shift, shift));
    const auto n = normals_of<double>(m, VertexWeighting::angle);
    for (auto v : m.vertices()) {
      const Vec3d want = ((m.point(v) - Vec3d(shift, -shift, shift)) / scale) / std::sqrt(3.0);
      for (int k = 0; k < 3; ++k) EXPECT_NEAR(n.vertex[std::size_t(v.idx())][k], want[k], 2e-16);
    }
  }
}

// Uniform and area weights see how many triangles of each square touch the corner (all the
// triangles have area 2, so both give the same): the normal is (k_x, k_y, k_z), normalized,
// with k the triangle counts per side, signed.
TEST(VertexNormals, triangulatedCubeUniformAndAreaCountTriangles) {
  const Mesh m = triangulated_cube();
  for (VertexWeighting w : {VertexWeighting::uniform, VertexWeighting::area}) {
    int uneven_corners = 0;
    const auto n = normals_of<double>(m, w);
    for (auto v : m.vertices()) {
      Vec3d k(0);
      for (auto f : m.vf_range(v)) k += m.calc_face_normal(f);  // exact axes here
      const Vec3d want = k.normalized();
      for (int i = 0; i < 3; ++i) EXPECT_NEAR(n.vertex[std::size_t(v.idx())][i], want[i], 1e-15);
      // and so a corner touched by 2, 1, 1 triangles is not the diagonal:
      const bool uneven = std::abs(k[0]) != std::abs(k[1]) || std::abs(k[1]) != std::abs(k[2]);
      if (uneven) {
        ++uneven_corners;
        EXPECT_GT(angle(n.vertex[std::size_t(v.idx())], m.point(v)), 0.1);
      }
    }
    EXPECT_EQ(uneven_corners, 6);  // this triangulation: 2 corners get (2,2,2), 6 do not
  }
}

TEST(VertexNormals, isolatedVertexGetsZero) {
  const Mesh m = mesh_of({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {5, 5, 5}}, {{0, 1, 2}});
  for (VertexWeighting w : kAllWeights) {
    const auto n = normals_of<double>(m, w);
    EXPECT_EQ(n.vertex[3], Vec3d(0));
    EXPECT_LE(angle(n.vertex[0], Vec3d(0, 0, 1)), 1e-15);
  }
}

TEST(VertexNormals, zeroAreaFaceHasWeightZero) {
  // A square of two triangles and, on its edge 1-2, a zero-area triangle (vertex 4 on the
  // line x = 1 through vertices 1 and 2).
  const Mesh m2 = mesh_of({{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {1, 2, 0}},
                          {{0, 1, 2}, {0, 2, 3}, {2, 1, 4}});
  for (VertexWeighting w : kAllWeights) {
    SCOPED_TRACE(to_string(w));
    const auto n = normals_of<double>(m2, w);
    EXPECT_EQ(n.face[2], Vec3d(0));
    for (int v = 0; v < 4; ++v) EXPECT_LE(angle(n.vertex[std::size_t(v)], Vec3d(0, 0, 1)), 1e-15);
    EXPECT_EQ(n.vertex[4], Vec3d(0));  // only a degenerate face: no normal
  }
}

TEST(VertexNormals, zeroLengthEdgeGivesNoNaN) {
  // Vertex 3 sits on vertex 1: triangle (1, 3, 2) has a zero-length edge.
  const Mesh m = mesh_of({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 0, 0}, {1, 1, 0}},
                         {{0, 1, 2}, {1, 3, 2}, {3, 4, 2}});
  for (VertexWeighting w : kAllWeights) {
    SCOPED_TRACE(to_string(w));
    const auto nd = normals_of<double>(m, w);
    const auto nf = normals_of<float>(m, w);
    for (std::size_t v = 0; v < 5; ++v) {
      ASSERT_TRUE(finite(nd.vertex[v]));
      ASSERT_TRUE(finite(nf.vertex[v]));
      EXPECT_LE(angle(nd.vertex[v], Vec3d(0, 0, 1)), 1e-15);
    }
  }
}

// A flat square whose second and third vertices share a position (a hunt's file: under angle
// and Max weights those two corners weigh 0, and Gouraud shaded that corner black), and a
// flat pentagon with a vertex in the middle of an edge (a straight corner: 0 under Max). Each
// vertex has only this face, with normal +z: every vertex normal is +z, by every weighting,
// with or without creases, one thread or two.
TEST(VertexNormals, cornersOfWeightZeroTakeTheirFaceNormal) {
  const std::vector<std::pair<const char*, Mesh>> meshes = {
      {"repeatedPosition", mesh_of({{0, 0, 0}, {1, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}},
                                   {{0, 1, 2, 3, 4}})},
      {"straightCorner", mesh_of({{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {2, 1, 0}, {0, 1, 0}},
                                 {{0, 1, 2, 3, 4}})},
      {"repeatedPositionTriangle",
       mesh_of({{0, 0, 0}, {1, 0, 0}, {1, 0, 0}, {1, 1, 0}}, {{0, 1, 3}, {1, 2, 3}})}};
  for (const auto& [name, m] : meshes)
    for (VertexWeighting w : kAllWeights)
      for (double crease : {180.0, 30.0}) {
        SCOPED_TRACE(std::string(name) + " " + to_string(w) + " crease " + std::to_string(crease));
        const FaceTable t = face_table(m, crease < 180);
        NormalOptions o;
        o.weighting = w;
        o.crease_angle_degrees = crease;
        Normals<double> n;
        compute_normals(t, o, n);
        int zero = 0;  // the triangle case's vertex 2 is on a degenerate face only: no normal
        for (std::size_t i = 0; i < n.vertex.size(); ++i) {
          if (std::string(name) == "repeatedPositionTriangle" && n.vertex[i] == Vec3d(0)) {
            ++zero;
            continue;
          }
          EXPECT_LE(angle(n.vertex[i], Vec3d(0, 0, 1)), 1e-15) << "vertex slot " << i;
        }
        EXPECT_LE(zero, 1);
      }
}

TEST(VertexNormals, foldedSheetFallsBackToHeaviestFace) {
  // Two triangles folded flat onto each other along edge 0-1: normals +z and -z cancel at
  // vertices 0 and 1. The larger face wins there.
  const Mesh m = mesh_of({{0, 0, 0}, {1, 0, 0}, {0.5, 1, 0}, {0.5, 2, 0}}, {{0, 1, 2}, {1, 0, 3}});
  for (VertexWeighting w : kAllWeights) {
    SCOPED_TRACE(to_string(w));
    const auto n = normals_of<double>(m, w);
    for (std::size_t v = 0; v < 4; ++v) {
      ASSERT_TRUE(finite(n.vertex[v]));
      EXPECT_NEAR(n.vertex[v].norm(), 1.0, 1e-15);
    }
    if (w == VertexWeighting::area) {
      EXPECT_LE(angle(n.vertex[0], Vec3d(0, 0, -1)), 1e-15);
    }
  }
}

TEST(VertexNormals, floatAndDoubleAgreeOnNeedles) {
  // A fan of needles around a vertex 1e6 from the origin: the thinnest edge is 1e-7 of the
  // others.
  const Vec3d o(1e6, -2e6, 5e5);
  std::vector<Vec3d> p = {o};
  std::vector<std::vector<int>> f;
  const int k = 12;
  for (int i = 0; i < k; ++i) {
    const double a = 2 * M_PI * i / k;
    p.push_back(o + rotate(Vec3d(std::cos(a), std::sin(a), 0.05 * std::sin(3 * a))));
  }
  for (int i = 0; i < k; ++i) f.push_back({0, 1 + i, 1 + (i + 1) % k});
  // and a needle on the rim
  p.push_back(o + rotate(Vec3d(1, 1e-7, 0)));
  f.push_back({1, int(p.size()) - 1, 2});
  const Mesh m = mesh_of(p, f);
  for (VertexWeighting w : kAllWeights) {
    SCOPED_TRACE(to_string(w));
    const auto nd = normals_of<double>(m, w);
    const auto nf = normals_of<float>(m, w);
    for (std::size_t v = 0; v < p.size(); ++v) {
      const Vec3d a = nd.vertex[v], b(nf.vertex[v][0], nf.vertex[v][1], nf.vertex[v][2]);
      EXPECT_LE(angle(a, b), 2e-6) << "vertex " << v;
    }
    for (std::size_t i = 0; i < nd.face.size(); ++i) {
      const Vec3d b(nf.face[i][0], nf.face[i][1], nf.face[i][2]);
      EXPECT_LE(angle(nd.face[i], b), 2e-6) << "face " << i;
    }
  }
}

TEST(VertexNormals, creaseSplitsCubeCornersIntoThree) {
  const Mesh m = triangulated_cube();
  const auto n = normals_of<double>(m, VertexWeighting::angle, FaceNormalMethod::newell, 80);
  EXPECT_EQ(n.vertex.size(), 24u);  // 8 corners x 3 sides
  const FaceTable t = face_table(m);
  for (std::size_t f = 0; f < t.face_count(); ++f)
    for (std::uint32_t c = t.face_start[f]; c < t.face_start[f + 1]; ++c)
      EXPECT_LE(angle(n.vertex[n.slot_of_corner(t, c)], n.face[f]), 1e-15);
  for (std::size_t v = 0; v < 8; ++v) EXPECT_EQ(n.slot_vertex[v], v);  // vertices keep their order
  // Crease 100 degrees: the 90 degree edges are smooth, one normal per corner.
  const auto smooth = normals_of<double>(m, VertexWeighting::angle, FaceNormalMethod::newell, 100);
  EXPECT_EQ(smooth.vertex.size(), 8u);
  const auto all = normals_of<double>(m, VertexWeighting::angle);
  for (std::size_t v = 0; v < 8; ++v) EXPECT_LE(angle(smooth.vertex[v], all.vertex[v]), 1e-15);
}

TEST(VertexNormals, creaseAngleEqualToTheDihedralIsSmooth) {
  // A crease is where normals differ by MORE than the angle: the cube's 90-degree edges at
  // crease_angle 90 stay smooth, so its 8 vertices keep one normal each, the uniform mean.
  const Mesh m = mesh_of({{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}},
                         {{0, 3, 2, 1}, {4, 5, 6, 7}, {0, 1, 5, 4}, {2, 3, 7, 6}, {0, 4, 7, 3}, {1, 2, 6, 5}});
  for (VertexWeighting w : {VertexWeighting::uniform, VertexWeighting::angle}) {
    const auto n = normals_of<double>(m, w, FaceNormalMethod::newell, 90);
    ASSERT_EQ(n.vertex.size(), 8u) << to_string(w);
    for (std::size_t v = 0; v < 8; ++v) {
      const Vec3d p = m.point(Mesh::VertexHandle(int(v)));
      const Vec3d diagonal = (p - Vec3d(0.5, 0.5, 0.5)).normalized();  // by symmetry
      EXPECT_LE(angle(n.vertex[v], diagonal), 1e-15) << to_string(w) << " vertex " << v;
    }
  }
  // Just below 90 every edge is a crease: 24 normals.
  EXPECT_EQ(normals_of<double>(m, VertexWeighting::uniform, FaceNormalMethod::newell, 89.999).vertex.size(), 24u);
}

TEST(VertexNormals, maxWeightsAreExactOnASphere) {
  // Max (1999): where a vertex and its neighbours lie on one sphere, his weights give the
  // sphere's normal exactly, whatever the triangles' shapes. The irregular icosphere's
  // vertices are on the unit sphere to rounding, so only rounding is left; the next best
  // weighting (angle) is off by about a degree there.
  ExactSurface e = make_surface({Surface::sphere, 3, true, 7});
  const auto max = normals_of<double>(e.mesh, VertexWeighting::max);
  const auto by_angle = normals_of<double>(e.mesh, VertexWeighting::angle);
  double worst_max = 0, worst_angle = 0;
  for (std::size_t v = 0; v < e.normals.size(); ++v) {
    const Vec3d exact = e.mesh.point(Mesh::VertexHandle(int(v))).normalized();
    worst_max = std::max(worst_max, angle(max.vertex[v], exact));
    worst_angle = std::max(worst_angle, angle(by_angle.vertex[v], exact));
  }
  EXPECT_LT(worst_max, 1e-9) << "radians";
  EXPECT_GT(worst_angle, 1e-3) << "the case does not tell Max's weights from others";
}

TEST(VertexNormals, reflexCornerOfAQuadWeighsItsInteriorAngle) {
  // A dart (0,0) (1,2) (0,1) (-1,2) in z = 0, counter-clockwise: its corner at (0,1) is
  // reflex, 270 degrees inside. A triangle on the dart's edge (0,1)-(-1,2) leans out of the
  // plane. Angle weights at (0,1): the dart 3 pi / 2, the triangle its own corner angle.
  const std::vector<Vec3d> p = {{0, 0, 0}, {1, 2, 0}, {0, 1, 0}, {-1, 2, 0}, {-1, 0.5, 1}};
  const Mesh m = mesh_of(p, {{0, 1, 2, 3}, {3, 2, 4}});
  const Vec3d nq(0, 0, 1);
  const Vec3d nt = OpenMesh::cross(p[2] - p[3], p[4] - p[3]).normalized();
  const Vec3d e1 = p[4] - p[2], e2 = p[3] - p[2];
  const double triangle_corner = std::acos(OpenMesh::dot(e1, e2) / (e1.norm() * e2.norm()));
  const Vec3d want = (nq * (1.5 * M_PI) + nt * triangle_corner).normalized();
  const auto n = normals_of<double>(m, VertexWeighting::angle);
  EXPECT_LE(angle(n.vertex[2], want), 1e-12);
  // The convex reading (90 degrees) would be this far off:
  EXPECT_GT(angle((nq * (0.5 * M_PI) + nt * triangle_corner).normalized(), want), 0.05);
}

TEST(VertexNormals, crossMethodUsesFileVertexOrder) {
  // The concave quad whose first corner is reflex: the face's first three vertices must be
  // the ones given to add_face, so the cross method flips.
  const Mesh m = mesh_of({{0, 2, 0}, {0.5, 1, 0}, {0, 0, 0}, {2, 1, 0}}, {{0, 1, 2, 3}});
  const auto c = normals_of<double>(m, VertexWeighting::uniform, FaceNormalMethod::cross);
  const auto nw = normals_of<double>(m, VertexWeighting::uniform, FaceNormalMethod::newell);
  EXPECT_LT(c.face[0][2], -0.99);
  EXPECT_GT(nw.face[0][2], 0.99);
}

// ------------------------------------------------------------- against OpenMesh's update_normals

TEST(Peer, agreesWithOpenMeshUpdateNormalsOnOrdinaryMeshes) {
  for (Surface s : {Surface::sphere, Surface::torus}) {
    SCOPED_TRACE(to_string(s));
    ExactSurface e = make_surface({s, s == Surface::sphere ? 3 : 24, true, 7});
    Mesh& m = e.mesh;
    m.request_face_normals();
    m.request_vertex_normals();
    m.update_normals();  // triangles: cross product; vertices: plain sum of unit face normals
    const auto ours = normals_of<double>(m, VertexWeighting::uniform);
    for (auto f : m.faces()) EXPECT_LE(angle(ours.face[std::size_t(f.idx())], m.normal(f)), 1e-6);
    for (auto v : m.vertices())
      EXPECT_LE(angle(ours.vertex[std::size_t(v.idx())], m.normal(v)), 1e-6);
  }
}

TEST(Peer, openMeshLosesASliverFarFromOriginWeDoNot) {
  // OpenMesh computes in the mesh's own scalar: in float, a needle 1e6 from the origin is lost.
  using FMesh = OpenMesh::PolyMesh_ArrayKernelT<>;
  const Vec3d o(1e6, 1e6, 1e6);
  const std::vector<Vec3d> p = {o, o + rotate({10, 0, 0}), o + rotate({10, 1e-2, 0})};
  FMesh fm;
  std::vector<FMesh::VertexHandle> h;
  for (const Vec3d& q : p)
    h.push_back(fm.add_vertex(FMesh::Point(float(q[0]), float(q[1]), float(q[2]))));
  auto f = fm.add_face(h);
  fm.request_face_normals();
  fm.update_face_normals();
  const FMesh::Normal on = fm.normal(f);
  const Vec3d exact = rotate({0, 0, 1});
  const double openmesh_error = angle(Vec3d(on[0], on[1], on[2]), exact);
  const Mesh m = mesh_of(p, {{0, 1, 2}});
  const auto ours_float = normals_of<float>(m, VertexWeighting::uniform);
  const Vec3d of(ours_float.face[0][0], ours_float.face[0][1], ours_float.face[0][2]);
  // Float coordinates near 1e6 are 1/16 apart: OpenMesh's normal is lost (zero) or wrong.
  EXPECT_TRUE(on.norm() < 0.5 || openmesh_error > 0.01) << openmesh_error;
  EXPECT_LE(angle(of, ref_unit(p)), 1e-5);
}

// ------------------------------------------------------------- generators

TEST(Generators, computedNormalsConvergeToExact) {
  for (Surface s : {Surface::sphere, Surface::ellipsoid, Surface::torus, Surface::uvsphere}) {
    for (bool irregular : {false, true}) {
      SCOPED_TRACE(std::string(to_string(s)) + (irregular ? " irregular" : " regular"));
      double previous = 1e9;
      const std::vector<int> res = s == Surface::sphere || s == Surface::ellipsoid
                                       ? std::vector<int>{2, 3, 4, 5}
                                       : std::vector<int>{16, 32, 64, 128};
      for (int r : res) {
        ExactSurface e = make_surface({s, r, irregular, 3});
        ASSERT_EQ(e.normals.size(), e.mesh.n_vertices());
        const auto n = normals_of<double>(e.mesh, VertexWeighting::angle);
        double mean = 0, worst = 0;
        for (std::size_t v = 0; v < e.normals.size(); ++v) {
          ASSERT_TRUE(finite(e.normals[v]));
          ASSERT_NEAR(e.normals[v].norm(), 1.0, 1e-12);
          const double a = angle(n.vertex[v], e.normals[v]);
          mean += a;
          worst = std::max(worst, a);
        }
        mean /= double(e.normals.size());
        // No folded-over triangle anywhere: even the worst vertex is within 20 degrees.
        EXPECT_LT(worst, 0.35);
        EXPECT_LT(mean, 0.2);             // outward and close: a flipped mesh would be near pi
        EXPECT_LT(mean, previous * 0.8);  // and closer at each finer level
        previous = mean;
      }
    }
  }
}

TEST(Generators, uvSpherePolesHaveTheLimitNormal) {
  ExactSurface e = make_surface({Surface::uvsphere, 16, false, 1});
  EXPECT_LE(angle(e.normals.front(), Vec3d(0, 0, -1)), 1e-15);
  EXPECT_LE(angle(e.normals.back(), Vec3d(0, 0, 1)), 1e-15);
}

TEST(Generators, resolutionForFacesReachesTheCount) {
  for (Surface s : {Surface::sphere, Surface::torus, Surface::uvsphere})
    for (std::size_t want : {1000u, 20000u, 100000u}) {
      ExactSurface e = make_surface({s, resolution_for_faces(s, want), false, 1});
      EXPECT_GE(e.mesh.n_faces(), want);
      if (s == Surface::torus) {
        EXPECT_LE(e.mesh.n_faces(), want * 5 / 4);
      }
    }
}

// Uniform weights on triangles sum no weights: a sum small enough to be in doubt is tested
// again with its weight counted. Here vertex 0's faces are +z, -z tilted by 3.5e-14 about x,
// and a zero-area one (weight 0): |sum| is 3.5e-14, above 64 eps times its weight of 2
// (2.84e-14), so the sum is not cancelled and its direction, +y, is the normal. The
// corner-count bound, or a weight of 3 for the degenerate face, would call it cancelled and
// take +z.
TEST(VertexNormals, nearlyCancelledUniformSumKeepsItsDirection) {
  const double e = 7e-14;
  const Mesh m = mesh_of({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 2, e}, {2, 0, 0}},
                         {{0, 1, 2}, {0, 3, 4}, {4, 1, 0}});
  for (int threads : {1, 2}) {
    const FaceTable t = face_table(m);
    Normals<double> n;
    compute_normals(t, NormalOptions{FaceNormalMethod::newell, VertexWeighting::uniform, 180,
                                     threads},
                    n);
    EXPECT_LE(angle(n.vertex[0], Vec3d(0, 1, 0)), 1e-9) << threads << " threads";
  }
}

TEST(VertexNormals, twoThreadsAgreeWithOne) {
  ExactSurface e = make_surface({Surface::torus, 40, true, 5});
  const FaceTable t = face_table(e.mesh);
  for (VertexWeighting w : kAllWeights) {
    SCOPED_TRACE(to_string(w));
    Normals<double> one, two;
    compute_normals(t, NormalOptions{FaceNormalMethod::newell, w, 180, 1}, one);
    compute_normals(t, NormalOptions{FaceNormalMethod::newell, w, 180, 2}, two);
    ASSERT_EQ(one.vertex.size(), two.vertex.size());
    for (std::size_t v = 0; v < one.vertex.size(); ++v)
      EXPECT_LE(angle(one.vertex[v], two.vertex[v]), 1e-14) << "vertex " << v;
    EXPECT_EQ(one.face, two.face);  // face normals do not depend on the split
  }
}

// The angle weights of a triangle take its smallest angle as pi minus the other two: on a
// needle that must still match the three-atan2 polygon path (a quad split the same way).
TEST(VertexNormals, triangleAngleShortcutMatchesDirectAngles) {
  const std::vector<Vec3d> p = {{0, 0, 0}, {1, 0, 0.1}, {1, 1e-6, 0}, {0.3, 0.9, 0.4}};
  const Mesh tri = mesh_of(p, {{0, 1, 2}, {0, 2, 3}});
  const auto n = normals_of<double>(tri, VertexWeighting::angle);
  // Reference: angle-weighted sum with each corner angle by atan2, in long double.
  for (std::size_t v = 0; v < p.size(); ++v) {
    LVec sum{0, 0, 0};
    for (const auto& f : std::vector<std::array<int, 3>>{{0, 1, 2}, {0, 2, 3}}) {
      for (int k = 0; k < 3; ++k) {
        if (std::size_t(f[std::size_t(k)]) != v) continue;
        const Vec3d& c = p[std::size_t(f[std::size_t(k)])];
        const LVec e1 = lsub(p[std::size_t(f[std::size_t((k + 1) % 3)])], c);
        const LVec e2 = lsub(p[std::size_t(f[std::size_t((k + 2) % 3)])], c);
        const long double ang = std::atan2(std::sqrt(lsq(lcross(e1, e2))),
                                           e1[0] * e2[0] + e1[1] * e2[1] + e1[2] * e2[2]);
        const Vec3d fn =
            ref_unit({p[std::size_t(f[0])], p[std::size_t(f[1])], p[std::size_t(f[2])]});
        for (int i = 0; i < 3; ++i) sum[std::size_t(i)] += ang * fn[i];
      }
    }
    const Vec3d ws{double(sum[0]), double(sum[1]), double(sum[2])};
    EXPECT_LE(angle(n.vertex[v], ws.normalized()), 1e-13) << "vertex " << v;
  }
}

// ------------------------------------------------------------- normals follow the file's vertices
//
// The contract (`normals.vertex`): "the faces around a vertex" are all the faces that name that
// vertex of the file, whatever the reader does to fit them into a mesh (copies share its
// normal); with creases, corners are grouped across the file's edges. The files below make the
// loader copy vertices (OpenMesh refuses some faces); every expectation is computed here from
// the file's own v and f lines, read by hand, never by meshlit's reader or normals.

namespace {

struct FileData {
  std::vector<Vec3d> points;
  std::vector<std::vector<std::uint32_t>> faces;  // 0-based file indices
};

// `v x y z` and `f a b c ...` (1-based, plain indices) lines of an OBJ; nothing else is used.
FileData obj_by_hand(const std::string& path) {
  FileData d;
  std::ifstream in(path);
  EXPECT_TRUE(in.good()) << path;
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

std::string test_file(const std::string& name) {
  return std::string(MESHLIT_TEST_DATA) + "/" + name;
}

// The textbook Newell sum, sum of p_i x p_(i+1) (the test files' faces are small and exact).
Vec3d textbook_newell(const std::vector<Vec3d>& p, const std::vector<std::uint32_t>& f) {
  Vec3d n(0);
  for (std::size_t i = 0; i < f.size(); ++i)
    n += OpenMesh::cross(p[f[i]], p[f[(i + 1) % f.size()]]);
  return n;
}

// What the contract says vertex v's normal is: the weighted sum over every face naming v in
// the file (its unit normal, right-hand rule, so a reversed face adds its inward normal),
// normalized. Weights by the definitions: 1, area, corner angle, or Max's (e1 x e2) /
// (|e1|^2 |e2|^2). Only faces in `only` when given (a crease group).
Vec3d contract_normal(const FileData& d, std::uint32_t v, VertexWeighting w,
                      const std::vector<std::size_t>* only = nullptr) {
  Vec3d sum(0);
  for (std::size_t fi = 0; fi < d.faces.size(); ++fi) {
    if (only && std::find(only->begin(), only->end(), fi) == only->end()) continue;
    const auto& f = d.faces[fi];
    const auto at = std::find(f.begin(), f.end(), v);
    if (at == f.end()) continue;
    const std::size_t k = std::size_t(at - f.begin()), m = f.size();
    const Vec3d N = textbook_newell(d.points, f), n = N.normalized();
    const Vec3d e1 = d.points[f[(k + 1) % m]] - d.points[v];
    const Vec3d e2 = d.points[f[(k + m - 1) % m]] - d.points[v];
    switch (w) {
      case VertexWeighting::uniform:
        sum += n;
        break;
      case VertexWeighting::area:
        sum += n * (N.norm() / 2);
        break;
      case VertexWeighting::angle:
        sum += n * std::atan2(OpenMesh::cross(e1, e2).norm(), OpenMesh::dot(e1, e2));
        break;
      case VertexWeighting::max:
        sum += OpenMesh::cross(e1, e2) / (e1.sqrnorm() * e2.sqrnorm());
        break;
    }
  }
  return sum.normalized();
}

template <class T>
Vec3d as_d(const OpenMesh::VectorT<T, 3>& v) {
  return Vec3d(double(v[0]), double(v[1]), double(v[2]));
}

struct CopiesCase {
  std::string name;
  std::string file;
  std::size_t copies;  // vertices the loader adds: the case must exercise them
};
void PrintTo(const CopiesCase& c, std::ostream* os) {
  *os << c.name;
}

const CopiesCase kCopies[] = {
    {"cubeInconsistentWinding", "fix_cube_inconsistent_winding.obj", 5},
    {"nonManifoldEdge", "fix_nonmanifold_edge.obj", 1},
    {"flippedTetrahedron", "fix_flipped_tetra.obj", 2},
    {"flippedStrip", "fix_flipped_strip.obj", 1},
};

class CopiesFollowTheFile : public ::testing::TestWithParam<CopiesCase> {};

}  // namespace

// No creases: every weighting, float and double, one and two threads. A copy has exactly
// (bit for bit) its file vertex's normal, and that is the contract's normal from the file.
TEST_P(CopiesFollowTheFile, everyCopyHasItsFileVertexNormal) {
  const CopiesCase& c = GetParam();
  const FileData d = obj_by_hand(test_file(c.file));
  const LoadedMesh m = read_mesh_file(test_file(c.file));
  ASSERT_EQ(m.file_vertex_count, d.points.size());
  ASSERT_EQ(m.mesh.n_vertices(), d.points.size() + c.copies) << "the case makes copies";
  const FaceTable t = face_table(m);
  for (VertexWeighting w : kAllWeights)
    for (int threads : {1, 2}) {
      SCOPED_TRACE(std::string(to_string(w)) + " threads " + std::to_string(threads));
      Normals<double> nd;
      Normals<float> nf;
      compute_normals(t, NormalOptions{FaceNormalMethod::newell, w, 180, threads}, nd);
      compute_normals(t, NormalOptions{FaceNormalMethod::newell, w, 180, threads}, nf);
      ASSERT_EQ(nd.vertex.size(), m.mesh.n_vertices());  // per mesh vertex, as before
      ASSERT_EQ(nf.vertex.size(), m.mesh.n_vertices());
      for (std::size_t v = 0; v < m.mesh.n_vertices(); ++v) {
        const std::uint32_t fv = m.file_vertex[v];
        const Vec3d want = contract_normal(d, fv, w);
        EXPECT_LE(angle(nd.vertex[v], want), 1e-15) << "mesh vertex " << v << " file " << fv;
        EXPECT_LE(angle(as_d(nf.vertex[v]), want), 3e-7) << "mesh vertex " << v;
        EXPECT_EQ(nd.vertex[v], nd.vertex[fv]) << "copy " << v << " of " << fv;
        EXPECT_EQ(nf.vertex[v], nf.vertex[fv]) << "copy " << v << " of " << fv;
      }
    }
}

// Creases at 100 degrees: some edges of these files are smooth and some are creases (a face
// reversed against its neighbour in one plane is 180 degrees from it). The groups are worked
// out here from the file's faces, and a copy's corners must share its original's slot across
// every smooth edge of the file.
TEST_P(CopiesFollowTheFile, smoothFileEdgesJoinCopiesWithTheirOriginal) {
  const CopiesCase& c = GetParam();
  const FileData d = obj_by_hand(test_file(c.file));
  const LoadedMesh m = read_mesh_file(test_file(c.file));
  const FaceTable t = face_table(m, true);
  for (VertexWeighting w : kAllWeights) {
    SCOPED_TRACE(to_string(w));
    Normals<double> n;
    compute_normals(t, NormalOptions{FaceNormalMethod::newell, w, 100}, n);
    // The groups by hand: faces at a file vertex joined where they share a file edge there
    // and their normals are within 100 degrees.
    for (std::size_t f = 0; f < t.face_count(); ++f)
      for (std::uint32_t k = t.face_start[f]; k < t.face_start[f + 1]; ++k) {
        const std::uint32_t fv = m.file_vertex[t.corner_vertex[k]];
        std::vector<std::size_t> group = {f};
        for (bool grew = true; grew;) {
          grew = false;
          for (std::size_t g = 0; g < d.faces.size(); ++g) {
            const auto& fg = d.faces[g];
            if (std::find(group.begin(), group.end(), g) != group.end() ||
                std::find(fg.begin(), fg.end(), fv) == fg.end())
              continue;
            for (std::size_t h : group) {
              const auto& fh = d.faces[h];
              // an edge at fv: a vertex next to fv in both faces
              bool share = false;
              for (std::size_t i = 0; i < fg.size(); ++i)
                for (std::size_t j = 0; j < fh.size(); ++j)
                  if (fg[i] == fv && fh[j] == fv)
                    for (std::uint32_t a : {fg[(i + 1) % fg.size()], fg[(i + fg.size() - 1) % fg.size()]})
                      for (std::uint32_t b : {fh[(j + 1) % fh.size()], fh[(j + fh.size() - 1) % fh.size()]})
                        share = share || a == b;
              const Vec3d ng = textbook_newell(d.points, fg).normalized();
              const Vec3d nh = textbook_newell(d.points, fh).normalized();
              if (share && OpenMesh::dot(ng, nh) >= std::cos(100 * M_PI / 180)) {
                group.push_back(g);
                grew = true;
                break;
              }
            }
          }
        }
        EXPECT_LE(angle(n.vertex[n.slot_of_corner(t, k)], contract_normal(d, fv, w, &group)),
                  1e-15)
            << "face " << f << " file vertex " << fv;
        // Corners of one group share a slot, whichever mesh vertex (copy or not) they are on.
        for (std::size_t g : group)
          for (std::uint32_t k2 = t.face_start[g]; k2 < t.face_start[g + 1]; ++k2)
            if (m.file_vertex[t.corner_vertex[k2]] == fv) {
              EXPECT_EQ(n.slot_of_corner(t, k2), n.slot_of_corner(t, k))
                  << "faces " << f << " and " << g << " at file vertex " << fv;
            }
      }
  }
}

INSTANTIATE_TEST_SUITE_P(Files, CopiesFollowTheFile, ::testing::ValuesIn(kCopies),
                         [](const ::testing::TestParamInfo<CopiesCase>& info) {
                           return info.param.name;
                         });

// The box of fix_cube_inconsistent_winding.obj against the same box wound consistently: a
// reversed face adds its inward normal (right-hand rule), so a corner touching one differs
// from the consistent box by exactly that sign; the two corners touching no reversed face
// (file vertices 0 and 2) are the same. By hand, uniform weights: the consistent box's corner
// normals are (+-1, +-1, +-1)/sqrt 3 outward; reversing +z and +x flips those components.
TEST(FileVertexNormals, cubeInconsistentWindingAgainstTheConsistentCube) {
  const FileData d = obj_by_hand(test_file("fix_cube_inconsistent_winding.obj"));
  ASSERT_EQ(d.points.size(), 8u);
  ASSERT_EQ(d.faces.size(), 6u);
  FileData consistent = d;
  const std::size_t reversed[] = {1, 5};  // lines 14 and 18: +z and +x
  for (std::size_t f : reversed)
    std::reverse(consistent.faces[f].begin() + 1, consistent.faces[f].end());
  std::vector<std::array<double, 3>> pts;
  for (const Vec3d& p : d.points) pts.push_back({p[0], p[1], p[2]});
  std::vector<std::vector<int>> fixed;
  for (const auto& f : consistent.faces) fixed.emplace_back(f.begin(), f.end());
  const LoadedMesh good = mesh_from_polygons(pts, fixed, "consistent box");
  const LoadedMesh bad = read_mesh_file(test_file("fix_cube_inconsistent_winding.obj"));
  ASSERT_EQ(good.mesh.n_vertices(), 8u) << "the consistent box needs no copies";
  ASSERT_GT(bad.mesh.n_vertices(), 8u);
  const FaceTable tg = face_table(good), tb = face_table(bad);
  // The box's centre is (0.5, 1, 2): outward is the sign of each coordinate against it.
  const Vec3d centre(0.5, 1, 2);
  for (VertexWeighting w : kAllWeights) {
    SCOPED_TRACE(to_string(w));
    Normals<double> ng, nb;
    compute_normals(tg, NormalOptions{FaceNormalMethod::newell, w}, ng);
    compute_normals(tb, NormalOptions{FaceNormalMethod::newell, w}, nb);
    for (std::uint32_t v = 0; v < 8; ++v) {
      SCOPED_TRACE("file vertex " + std::to_string(v));
      // The same weighted sums by hand over the consistent box's outward faces, with the sign
      // of each face as the file winds it.
      Vec3d want_good(0), want_bad(0);
      for (std::size_t f = 0; f < 6; ++f) {
        const auto& face = consistent.faces[f];
        if (std::find(face.begin(), face.end(), v) == face.end()) continue;
        const std::vector<std::size_t> one = {f};
        const Vec3d part = contract_normal(consistent, v, w, &one);
        // each side is a rectangle: every weight here is the same positive number per face,
        // so the normalized sum of the parts scaled by that weight is the contract's
        const Vec3d e = consistent.points[face[1]] - consistent.points[face[0]];
        const Vec3d g = consistent.points[face[3]] - consistent.points[face[0]];
        const double area = e.norm() * g.norm();
        const double weight = w == VertexWeighting::uniform ? 1
                              : w == VertexWeighting::area  ? area
                              : w == VertexWeighting::angle ? M_PI / 2
                                                            : 1 / area;
        const bool is_reversed = f == reversed[0] || f == reversed[1];
        want_good += part * weight;
        want_bad += part * (is_reversed ? -weight : weight);
      }
      EXPECT_LE(angle(ng.vertex[v], want_good.normalized()), 1e-15);
      EXPECT_LE(angle(nb.vertex[v], want_bad.normalized()), 1e-15);
      EXPECT_LE(angle(nb.vertex[v], contract_normal(d, v, w)), 1e-15);
      if (w == VertexWeighting::uniform) {  // the hand values
        Vec3d out(d.points[v][0] > centre[0] ? 1 : -1, d.points[v][1] > centre[1] ? 1 : -1,
                  d.points[v][2] > centre[2] ? 1 : -1);
        EXPECT_LE(angle(ng.vertex[v], out / std::sqrt(3.0)), 1e-15);
        Vec3d flipped = out;
        if (out[2] > 0) flipped[2] = -1;  // on the reversed +z face
        if (out[0] > 0) flipped[0] = -1;  // on the reversed +x face
        EXPECT_LE(angle(nb.vertex[v], flipped / std::sqrt(3.0)), 1e-15);
      }
      const bool touches_reversed = d.points[v][0] > centre[0] || d.points[v][2] > centre[2];
      if (touches_reversed)
        EXPECT_GT(angle(nb.vertex[v], ng.vertex[v]), 0.1);
      else
        EXPECT_LE(angle(nb.vertex[v], ng.vertex[v]), 1e-15);
    }
    // Every copy the loader made carries its file vertex's normal.
    for (std::size_t v = 8; v < bad.mesh.n_vertices(); ++v)
      EXPECT_EQ(nb.vertex[v], nb.vertex[bad.file_vertex[v]]) << "copy " << v;
  }
}

// Creases at 60 degrees on the inconsistent box: every edge is 90 degrees (a reversed face's
// inward normal is still perpendicular to its neighbours'), so every corner is its own group:
// 8 x 3 = 24 slots, the file's 8 first, each with its face's normal as the file winds it.
TEST(FileVertexNormals, cubeInconsistentWindingCreasedAt60) {
  const FileData d = obj_by_hand(test_file("fix_cube_inconsistent_winding.obj"));
  const LoadedMesh m = read_mesh_file(test_file("fix_cube_inconsistent_winding.obj"));
  const FaceTable t = face_table(m, true);
  Normals<double> n;
  compute_normals(t, NormalOptions{FaceNormalMethod::newell, VertexWeighting::angle, 60}, n);
  EXPECT_EQ(n.vertex.size(), 24u);
  ASSERT_EQ(n.slot_vertex.size(), n.vertex.size());
  std::vector<std::uint32_t> seen;
  for (std::size_t f = 0; f < t.face_count(); ++f)
    for (std::uint32_t c = t.face_start[f]; c < t.face_start[f + 1]; ++c) {
      const std::uint32_t s = n.corner_slot[c];
      EXPECT_LE(angle(n.vertex[s], textbook_newell(d.points, d.faces[f])), 1e-15) << "face " << f;
      EXPECT_EQ(n.slot_vertex[s], m.file_vertex[t.corner_vertex[c]]) << "a file vertex";
      EXPECT_EQ(std::count(seen.begin(), seen.end(), s), 0) << "slot " << s << " twice";
      seen.push_back(s);
    }
  for (std::uint32_t v = 0; v < 8; ++v) EXPECT_EQ(n.slot_vertex[v], v);  // the file's order
}

// A box of triangles (each side split along a diagonal), two sides wound the other way, and
// creases at 60 degrees: the diagonal inside a side is flat and smooth, the box's edges are
// creases. Each corner of the box gets one normal per side, 24 in all, and the corners of the
// side's two triangles share it even where the loader put them on a copy and on the original.
TEST(FileVertexNormals, creasedTriangleBoxSplitsCopiesOnlyAlongCreases) {
  std::vector<std::array<double, 3>> pts;
  for (int i = 0; i < 8; ++i) pts.push_back({i & 1 ? 1.0 : 0.0, i & 2 ? 2.0 : 0.0, i & 4 ? 3.0 : 0.0});
  // sides outward: -z +z -y +y -x +x; the +z and +x sides reversed
  const int q[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                       {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  const bool reversed[6] = {false, true, false, false, false, true};
  std::vector<std::vector<int>> faces;
  std::vector<int> side_of;
  std::vector<Vec3d> side_normal(6);
  for (int s = 0; s < 6; ++s) {
    std::vector<int> quad(q[s], q[s] + 4);
    if (reversed[s]) std::reverse(quad.begin(), quad.end());
    faces.push_back({quad[0], quad[1], quad[2]});
    faces.push_back({quad[0], quad[2], quad[3]});
    side_of.push_back(s);
    side_of.push_back(s);
    // by hand: the side's axis, negated where reversed
    const Vec3d axis[6] = {{0, 0, -1}, {0, 0, 1}, {0, -1, 0}, {0, 1, 0}, {-1, 0, 0}, {1, 0, 0}};
    side_normal[std::size_t(s)] = reversed[s] ? -axis[s] : axis[s];
  }
  const LoadedMesh m = mesh_from_polygons(pts, faces, "creased box");
  ASSERT_GT(m.mesh.n_vertices(), 8u) << "the reversed sides need copies";
  const FaceTable t = face_table(m, true);
  for (VertexWeighting w : kAllWeights) {
    SCOPED_TRACE(to_string(w));
    Normals<double> n;
    compute_normals(t, NormalOptions{FaceNormalMethod::newell, w, 60}, n);
    EXPECT_EQ(n.vertex.size(), 24u);
    std::map<std::pair<std::uint32_t, int>, std::uint32_t> slot_of;  // (file vertex, side)
    std::size_t joined_across_copy = 0;
    std::map<std::pair<std::uint32_t, int>, std::uint32_t> mesh_vertex_of;
    for (std::size_t f = 0; f < t.face_count(); ++f)
      for (std::uint32_t c = t.face_start[f]; c < t.face_start[f + 1]; ++c) {
        const std::uint32_t fv = m.file_vertex[t.corner_vertex[c]];
        const auto key = std::make_pair(fv, side_of[f]);
        const std::uint32_t s = n.corner_slot[c];
        EXPECT_LE(angle(n.vertex[s], side_normal[std::size_t(side_of[f])]), 1e-15);
        if (slot_of.count(key)) {
          EXPECT_EQ(slot_of[key], s) << "file vertex " << fv << " side " << side_of[f];
          if (mesh_vertex_of[key] != t.corner_vertex[c]) ++joined_across_copy;
        } else {
          slot_of[key] = s;
          mesh_vertex_of[key] = t.corner_vertex[c];
        }
      }
    EXPECT_EQ(slot_of.size(), 24u);
    std::set<std::uint32_t> distinct;
    for (const auto& kv : slot_of) distinct.insert(kv.second);
    EXPECT_EQ(distinct.size(), 24u) << "one slot per corner of the box and side";
    EXPECT_GT(joined_across_copy, 0u) << "a copy and its original share a slot somewhere";
  }
}

// The bowtie: two fans meet at file vertex 0 (coplanar, both +z, by hand). Without creases it
// has one normal; with creases each fan gets its own slot, even at 179 degrees, because the
// fans share no edge.
TEST(FileVertexNormals, bowtieGetsOneNormalPerFanWithCreases) {
  const LoadedMesh m = read_mesh_file(test_file("ok_bowtie.obj"));
  const FaceTable t = face_table(m, true);
  const std::uint32_t c0 = t.face_start[0], c1 = t.face_start[1];  // both at vertex 0
  ASSERT_EQ(t.corner_vertex[c0], 0u);
  ASSERT_EQ(t.corner_vertex[c1], 0u);
  for (VertexWeighting w : kAllWeights) {
    SCOPED_TRACE(to_string(w));
    Normals<double> smooth;
    compute_normals(t, NormalOptions{FaceNormalMethod::newell, w}, smooth);
    EXPECT_EQ(smooth.vertex.size(), 5u);
    EXPECT_LE(angle(smooth.vertex[0], Vec3d(0, 0, 1)), 1e-15);
    for (double crease : {60.0, 179.0}) {
      Normals<double> n;
      compute_normals(t, NormalOptions{FaceNormalMethod::newell, w, crease}, n);
      EXPECT_EQ(n.vertex.size(), 6u) << "crease " << crease;
      EXPECT_NE(n.corner_slot[c0], n.corner_slot[c1]) << "crease " << crease;
      EXPECT_EQ(n.slot_vertex[n.corner_slot[c1]], 0u);
      EXPECT_LE(angle(n.vertex[n.corner_slot[c0]], Vec3d(0, 0, 1)), 1e-15);
      EXPECT_LE(angle(n.vertex[n.corner_slot[c1]], Vec3d(0, 0, 1)), 1e-15);
    }
  }
}

// The non-manifold edge: three triangles on the file's edge 0-1, faces 0 and 1 in the plane
// z = 0 (+z), face 2 standing up (-y), on a copy of vertex 0. By hand, uniform: vertex 0 and
// its copy (0, -1, 2)/sqrt 5. Creases at 60: faces 0 and 1 join across the edge, face 2 does
// not, at vertex 0 (copy) and at vertex 1 (no copy) alike: 7 slots.
TEST(FileVertexNormals, nonManifoldEdgeByHand) {
  const LoadedMesh m = read_mesh_file(test_file("fix_nonmanifold_edge.obj"));
  ASSERT_EQ(m.mesh.n_vertices(), 6u);
  ASSERT_EQ(m.file_vertex[5], 0u);
  const FaceTable t = face_table(m, true);
  Normals<double> n;
  compute_normals(t, NormalOptions{}, n);
  EXPECT_LE(angle(n.vertex[0], Vec3d(0, -1, 2) / std::sqrt(5.0)), 1e-15);
  EXPECT_EQ(n.vertex[5], n.vertex[0]);
  EXPECT_LE(angle(n.vertex[1], Vec3d(0, -1, 2) / std::sqrt(5.0)), 1e-15);
  compute_normals(t, NormalOptions{FaceNormalMethod::newell, VertexWeighting::uniform, 60}, n);
  EXPECT_EQ(n.vertex.size(), 7u);
  // corners: face f's corner at file vertex v
  auto corner = [&](std::size_t f, std::uint32_t v) {
    for (std::uint32_t c = t.face_start[f]; c < t.face_start[f + 1]; ++c)
      if (m.file_vertex[t.corner_vertex[c]] == v) return c;
    ADD_FAILURE() << "face " << f << " has no vertex " << v;
    return t.face_start[f];
  };
  for (std::uint32_t v : {0u, 1u}) {
    SCOPED_TRACE("file vertex " + std::to_string(v));
    EXPECT_EQ(n.corner_slot[corner(0, v)], n.corner_slot[corner(1, v)]);
    EXPECT_NE(n.corner_slot[corner(0, v)], n.corner_slot[corner(2, v)]);
    EXPECT_LE(angle(n.vertex[n.corner_slot[corner(0, v)]], Vec3d(0, 0, 1)), 1e-15);
    EXPECT_LE(angle(n.vertex[n.corner_slot[corner(2, v)]], Vec3d(0, -1, 0)), 1e-15);
  }
}

// The readers record each face's corners as they add it (LoadedMesh::face_start and
// corner_vertex), and face_table(LoadedMesh) takes that record instead of walking the
// half-edges. Every file the loader keeps (copies made for refused faces, repeats removed,
// faces dropped, strips split, every format) must give the walk's table exactly.
TEST(FaceTableFromTheReader, isTheHalfedgeWalkForEveryTestFile) {
  std::size_t files = 0, with_copies = 0;
  for (const char* name :
       {"ok_cube.obj", "ok_cube.off", "ok_cube.om", "ok_cube_ascii.ply", "ok_cube_binary_le.ply",
        "ok_cube_binary_be.ply", "ok_cube_ascii.stl", "ok_cube_binary.stl", "ok_cube_binary.vtk",
        "ok_cube_binary.vtp", "ok_polys.vtp", "ok_strip.vtk", "ok_quad_v5_metadata.vtk",
        "ok_bowtie.obj", "ok_genus2.obj", "ok_forward_reference.obj", "obj_features.obj",
        "fix_cube_inconsistent_winding.obj", "fix_flipped_strip.obj", "fix_flipped_tetra.obj",
        "fix_nonmanifold_edge.obj", "fix_off_repeat.off", "fix_orphan_copy.obj",
        "fix_repeat_consecutive.obj", "fix_repeat_cyclic.obj", "fix_stl_degenerate.stl",
        "fix_too_few.obj", "fix_vertex_twice.obj", "precision_sliver.obj"}) {
    SCOPED_TRACE(name);
    const LoadedMesh lm = read_mesh_file(test_file(name));
    ASSERT_EQ(lm.face_start.size(), lm.mesh.n_faces() + 1) << "the reader kept no record";
    const FaceTable recorded = face_table(lm), walked = face_table(lm.mesh);
    // The record itself is the walk, and it is what the table holds.
    EXPECT_EQ(lm.face_start, walked.face_start);
    EXPECT_EQ(lm.corner_vertex, walked.corner_vertex);
    EXPECT_EQ(recorded.face_start, walked.face_start);
    EXPECT_EQ(recorded.corner_vertex, walked.corner_vertex);
    ASSERT_EQ(recorded.points.size(), walked.points.size());
    for (std::size_t v = 0; v < walked.points.size(); ++v)
      EXPECT_EQ(recorded.points[v], walked.points[v]) << "vertex " << v;
    EXPECT_EQ(recorded.extent, walked.extent);
    // The renderer's view of the same record, without the copy: the same arrays, and the
    // same normals to the bit.
    FaceTableView view;
    ASSERT_TRUE(recorded_face_table(lm, view));
    EXPECT_EQ(std::vector<std::uint32_t>(view.face_start.begin(), view.face_start.end()),
              recorded.face_start);
    EXPECT_EQ(std::vector<std::uint32_t>(view.corner_vertex.begin(), view.corner_vertex.end()),
              recorded.corner_vertex);
    EXPECT_EQ(std::vector<std::uint32_t>(view.file_vertex.begin(), view.file_vertex.end()),
              recorded.file_vertex);
    EXPECT_EQ(view.file_vertex_count(), recorded.file_vertex_count());
    ASSERT_EQ(view.points.size(), recorded.points.size());
    for (std::size_t v = 0; v < view.points.size(); ++v)
      EXPECT_EQ(view.points[v], recorded.points[v]) << "vertex " << v;
    EXPECT_EQ(view.extent, recorded.extent);
    Normals<double> from_view, from_table;
    compute_normals(view, NormalOptions{}, from_view);
    compute_normals(recorded, NormalOptions{}, from_table);
    EXPECT_EQ(from_view.vertex, from_table.vertex);
    EXPECT_EQ(from_view.face, from_table.face);
    ++files;
    if (lm.mesh.n_vertices() > lm.file_vertex_count) ++with_copies;
  }
  EXPECT_GE(with_copies, 3u) << "the list must hold files whose faces were given copies";
  EXPECT_EQ(files, 29u);
}

// A mesh changed after reading without clearing the record (a face more) is walked: the
// record is taken only where its counts are the mesh's.
TEST(FaceTableFromTheReader, aRecordThatNoLongerFitsIsNotUsed) {
  LoadedMesh lm = read_mesh_file(test_file("fix_nonmanifold_edge.obj"));
  const auto v = [&](int i) { return Mesh::VertexHandle(i); };
  const int n = int(lm.mesh.n_vertices());
  lm.mesh.add_face(v(n - 1), lm.mesh.add_vertex(Vec3d(9, 9, 9)), lm.mesh.add_vertex(Vec3d(9, 8, 9)));
  const FaceTable t = face_table(lm);
  EXPECT_EQ(t.face_count(), lm.mesh.n_faces());
  EXPECT_EQ(t.corner_vertex, face_table(lm.mesh).corner_vertex);
  FaceTableView untouched;
  EXPECT_FALSE(recorded_face_table(lm, untouched)) << "no view of a record that no longer fits";
  EXPECT_EQ(untouched.face_count(), 0u);
}

// Quads first, triangles after: the second thread's half is all triangles (the loop for
// triangles only) while its corners do not start at 3 per face before it. A wavy sheet, so
// that the normals differ from face to face.
TEST(VertexNormals, trianglesAfterPolygonsOnTwoThreads) {
  const int n = 12;
  Mesh m;
  std::vector<Mesh::VertexHandle> v;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i)
      v.push_back(m.add_vertex(Vec3d(i, j, 0.3 * std::sin(i) * std::cos(0.7 * j))));
  auto at = [&](int i, int j) { return v[std::size_t(j * (n + 1) + i)]; };
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      if (j < n / 3) {
        m.add_face(std::vector<Mesh::VertexHandle>{at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1)});
      } else {
        m.add_face(at(i, j), at(i + 1, j), at(i + 1, j + 1));
        m.add_face(at(i, j), at(i + 1, j + 1), at(i, j + 1));
      }
    }
  const FaceTable t = face_table(m);
  ASSERT_GT(t.face_start[t.face_count() / 2], 3 * (t.face_count() / 2)) << "quads come first";
  Normals<double> one, two;
  compute_normals(t, NormalOptions{FaceNormalMethod::newell, VertexWeighting::uniform, 180, 1}, one);
  compute_normals(t, NormalOptions{FaceNormalMethod::newell, VertexWeighting::uniform, 180, 2}, two);
  EXPECT_EQ(one.face, two.face);
  for (std::size_t f = 0; f < t.face_count(); ++f) {
    std::vector<Vec3d> p;
    std::vector<std::uint32_t> idx;
    for (std::uint32_t c = t.face_start[f]; c < t.face_start[f + 1]; ++c) {
      idx.push_back(std::uint32_t(p.size()));
      p.push_back(t.points[t.corner_vertex[c]]);
    }
    EXPECT_LE(angle(two.face[f], textbook_newell(p, idx)), 1e-12) << "face " << f;
  }
  for (std::size_t i = 0; i < one.vertex.size(); ++i)
    EXPECT_LE(angle(one.vertex[i], two.vertex[i]), 1e-14) << "vertex " << i;
}

// Leaving the face normals out (what Gouraud and Phong ask for) changes no vertex normal by a
// bit, on the hard cases above and on every mesh file of the suite.
TEST(VertexNormals, withoutFaceNormalsTheVertexNormalsAreTheSame) {
  std::vector<Mesh> meshes = {
      mesh_of({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {5, 5, 5}}, {{0, 1, 2}}),
      mesh_of({{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {1, 2, 0}},
              {{0, 1, 2}, {0, 2, 3}, {2, 1, 4}}),
      mesh_of({{0, 0, 0}, {1, 0, 0}, {0.5, 1, 0}, {0.5, 2, 0}}, {{0, 1, 2}, {1, 0, 3}}),
      mesh_of({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 2, 2e-13}, {2, 0, 0}}, {{0, 1, 2}, {0, 3, 4}}),
      make_surface({Surface::torus, 40, true, 5}).mesh};
  for (const char* f : {"fix_cube_inconsistent_winding.obj", "fix_flipped_tetra.obj", "fix_nonmanifold_edge.obj", "fix_orphan_copy.obj"})
    meshes.push_back(read_mesh_file(test_file(f)).mesh);
  for (const Mesh& m : meshes)
    for (VertexWeighting w : kAllWeights)
      for (int threads : {1, 2}) {
        SCOPED_TRACE(std::string(to_string(w)) + ", " + std::to_string(threads) + " threads");
        const FaceTable t = face_table(m);
        NormalOptions o{FaceNormalMethod::newell, w, 180, threads};
        Normals<double> with, without;
        Normals<float> with_f, without_f;
        compute_normals(t, o, with);
        compute_normals(t, o, with_f);
        o.face_normals = false;
        compute_normals(t, o, without);
        compute_normals(t, o, without_f);
        EXPECT_TRUE(without.face.empty());
        EXPECT_EQ(with.vertex, without.vertex);
        EXPECT_EQ(with_f.vertex, without_f.vertex);
      }
}

// ------------------------------------------------------------------------------- fins (creases)
//
// Many faces on one edge (a fin): the crease grouping is the union over every pair of faces on
// an edge that the crease test accepts. The code tests a few faces pairwise and sorts larger
// fins about their edge; either way the slots must be the pairwise ones exactly, near the
// threshold too.

namespace {

// The crease test of compute_normals, as it decides: the dot product of the stored normals,
// atan2 within 1e-9 of the threshold, and a degenerate face smooth with any. Equal slots need
// the very rule, not just the angle: pairs at the threshold are decided by rounding.
bool smooth_pair(const Vec3d& a, const Vec3d& b, double crease_degrees) {
  if (a.sqrnorm() == 0 || b.sqrnorm() == 0) return true;
  const double limit = crease_degrees * M_PI / 180, cos_limit = std::cos(limit);
  const double d = OpenMesh::dot(a, b);
  if (d > cos_limit + 1e-9) return true;
  if (d < cos_limit - 1e-9) return false;
  return angle_between(a, b) <= limit;
}

// Every pair of faces, every pair of their edges naming the same two file vertices: joins
// their corners at both ends where smooth. Returns each corner's group (its least corner).
template <class T>
std::vector<std::uint32_t> pairwise_crease_groups(const FaceTable& t, const Normals<T>& n,
                                                  double crease_degrees) {
  const std::size_t nc = t.corner_vertex.size();
  std::vector<std::uint32_t> parent(nc);
  for (std::uint32_t c = 0; c < nc; ++c) parent[c] = c;
  std::function<std::uint32_t(std::uint32_t)> root = [&](std::uint32_t c) {
    return parent[c] == c ? c : parent[c] = root(parent[c]);
  };
  auto join = [&](std::uint32_t a, std::uint32_t b) {
    a = root(a);
    b = root(b);
    parent[std::max(a, b)] = std::min(a, b);
  };
  auto file = [&](std::uint32_t c) { return t.file_vertex_of(t.corner_vertex[c]); };
  const std::size_t nf = t.face_count();
  for (std::size_t f = 0; f < nf; ++f)
    for (std::size_t g = f + 1; g < nf; ++g) {
      const Vec3d a(n.face[f][0], n.face[f][1], n.face[f][2]);
      const Vec3d b(n.face[g][0], n.face[g][1], n.face[g][2]);
      if (!smooth_pair(a, b, crease_degrees)) continue;
      for (std::uint32_t c = t.face_start[f]; c < t.face_start[f + 1]; ++c) {
        const std::uint32_t c2 = c + 1 == t.face_start[f + 1] ? t.face_start[f] : c + 1;
        for (std::uint32_t d = t.face_start[g]; d < t.face_start[g + 1]; ++d) {
          const std::uint32_t d2 = d + 1 == t.face_start[g + 1] ? t.face_start[g] : d + 1;
          if (file(c) == file(d) && file(c2) == file(d2)) {
            join(c, d);
            join(c2, d2);
          } else if (file(c) == file(d2) && file(c2) == file(d)) {
            join(c, d2);
            join(c2, d);
          }
        }
      }
    }
  std::vector<std::uint32_t> group(nc);
  for (std::uint32_t c = 0; c < nc; ++c) group[c] = root(c);
  return group;
}

// The slots are the groups, one for one.
void expect_slots_are_groups(const std::vector<std::uint32_t>& slot,
                             const std::vector<std::uint32_t>& group) {
  ASSERT_EQ(slot.size(), group.size());
  std::map<std::uint32_t, std::uint32_t> slot_group, group_slot;
  std::size_t wrong = 0;
  for (std::size_t c = 0; c < slot.size(); ++c) {
    const auto s = slot_group.emplace(slot[c], group[c]).first;
    const auto g = group_slot.emplace(group[c], slot[c]).first;
    if (s->second != group[c] || g->second != slot[c]) ++wrong;
  }
  EXPECT_EQ(wrong, 0u) << "corners whose slot is not their pairwise group";
}

// A fin of `faces` triangles (and a few non-planar quads) on the edge from file vertex 0 to 1,
// wound either way, their normals at random azimuths about the edge, some at the crease angle
// from another within rounding (1e-7 .. 0 radians off), some repeated, some degenerate (apex
// on the edge). Each face has apexes of its own.
LoadedMesh random_fin(std::mt19937& rng, int faces, double crease_degrees, bool axis_aligned) {
  std::uniform_real_distribution<double> u(-1, 1), turn(-M_PI, M_PI);
  std::uniform_int_distribution<int> kind(0, 19);
  const Vec3d p1 = axis_aligned ? Vec3d(0, 0, 1) : Vec3d(u(rng), u(rng), u(rng) + 2);
  const Vec3d dir = p1.normalized();
  const Vec3d e1 = OpenMesh::cross(dir, std::abs(dir[0]) < 0.9 ? Vec3d(1, 0, 0) : Vec3d(0, 1, 0))
                       .normalized(),
              e2 = OpenMesh::cross(dir, e1);
  std::vector<std::array<double, 3>> points{{0, 0, 0}, {p1[0], p1[1], p1[2]}};
  std::vector<std::vector<int>> list;
  auto add = [&](const Vec3d& p) {
    points.push_back({p[0], p[1], p[2]});
    return int(points.size()) - 1;
  };
  std::vector<double> azimuths;
  const double offsets[] = {1e-7, -1e-7, 1e-8, -1e-8, 1e-9, -1e-9, 1e-12, -1e-12, 0};
  for (int i = 0; i < faces; ++i) {
    double a = turn(rng);
    const int k = kind(rng);
    if (!azimuths.empty() && k < 8) {  // at the crease angle from an earlier face
      const double from = azimuths[std::size_t(rng() % azimuths.size())];
      a = from + (k % 2 ? 1 : -1) * crease_degrees * M_PI / 180 + offsets[rng() % 9];
    } else if (!azimuths.empty() && k < 10) {  // the same azimuth again
      a = azimuths[std::size_t(rng() % azimuths.size())];
    }
    azimuths.push_back(a);
    const double along = 0.5 + 0.4 * u(rng);
    const Vec3d foot = p1 * along;
    const bool flip = rng() % 2;
    if (k == 10) {  // degenerate: the apex on the edge
      const int apex = add(foot);
      list.push_back(flip ? std::vector<int>{1, 0, apex} : std::vector<int>{0, 1, apex});
    } else if (k == 11) {  // a non-planar quad: its normal leans along the edge
      const Vec3d out = e1 * std::cos(a) + e2 * std::sin(a);
      const int q2 = add(p1 + out + dir * (0.3 * u(rng)));
      const int q3 = add(out * 0.7 + e2 * (0.2 * u(rng)));
      list.push_back(flip ? std::vector<int>{1, 0, q3, q2} : std::vector<int>{0, 1, q2, q3});
    } else {
      const int apex = add(foot + (e1 * std::cos(a) + e2 * std::sin(a)) * (0.5 + std::abs(u(rng))));
      list.push_back(flip ? std::vector<int>{1, 0, apex} : std::vector<int>{0, 1, apex});
    }
  }
  return mesh_from_polygons(points, list, "fin");
}

template <class T>
void expect_fins_match_pairwise(int min_faces, int max_faces, int fins, unsigned seed) {
  std::mt19937 rng(seed);
  const double creases[] = {30, 60, 90, 0, 1, 179, 0.001, 45.5};
  for (int i = 0; i < fins; ++i) {
    const int faces = min_faces + int(rng() % unsigned(max_faces - min_faces + 1));
    const double crease = creases[rng() % 8];
    const bool axis_aligned = rng() % 2;
    SCOPED_TRACE("fin " + std::to_string(i) + ": " + std::to_string(faces) + " faces, crease " +
                 std::to_string(crease) + (axis_aligned ? ", edge along z" : ""));
    const LoadedMesh m = random_fin(rng, faces, crease, axis_aligned);
    const FaceTable t = face_table(m, true);
    ASSERT_FALSE(t.file_vertex.empty()) << "a fin has copies";
    Normals<T> n;
    compute_normals(t, NormalOptions{FaceNormalMethod::newell, VertexWeighting::uniform, crease}, n);
    expect_slots_are_groups(n.corner_slot, pairwise_crease_groups(t, n, crease));
    if (::testing::Test::HasFailure()) return;
  }
}

}  // namespace

TEST(FileVertexNormals, smallRandomFinsAreCreasedAsEveryPairwiseTestSays) {
  expect_fins_match_pairwise<double>(3, 40, 400, 1);
  expect_fins_match_pairwise<float>(3, 40, 400, 2);
}

// Past the pairwise count the faces are sorted about the edge: the same slots.
TEST(FileVertexNormals, largeRandomFinsAreCreasedAsEveryPairwiseTestSays) {
  expect_fins_match_pairwise<double>(33, 400, 60, 3);
  expect_fins_match_pairwise<float>(33, 400, 60, 4);
}

// 300000 triangles on one edge, all the way around it (the hostile-input hunt's fin): every
// pair of them was tested, 100000 took 33 s. Two fins: a full turn, where at 30 degrees every
// corner at the edge is in one group; and two arcs of 60 degrees, 60 apart, two groups. Not
// timed: LargeInput.* runs under ctest's TIMEOUT of 20 s, far below the pairwise test's minutes.
TEST(LargeInput, aFinOf300kTrianglesIsCreasedInLinearTime) {
  const int n = 300'000;
  for (const bool two_arcs : {false, true}) {
    SCOPED_TRACE(two_arcs ? "two arcs" : "a full turn");
    std::vector<std::array<double, 3>> points{{0, 0, 0}, {0, 0, 1}};
    std::vector<std::vector<int>> faces;
    for (int i = 0; i < n; ++i) {
      const double a = two_arcs ? (i % 2 ? M_PI : 0) + M_PI / 3 * i / n : 2 * M_PI * i / n;
      points.push_back({std::cos(a), std::sin(a), 0.5});
      faces.push_back({0, 1, i + 2});
    }
    const LoadedMesh m = mesh_from_polygons(points, faces, "fin");
    const FaceTable t = face_table(m, true);
    Normals<double> nd;
    Normals<float> nf;
    compute_normals(t, NormalOptions{FaceNormalMethod::newell, VertexWeighting::uniform, 30}, nd);
    compute_normals(t, NormalOptions{FaceNormalMethod::newell, VertexWeighting::uniform, 30}, nf);
    EXPECT_EQ(nd.corner_slot, nf.corner_slot);
    const std::size_t groups = two_arcs ? 2 : 1;
    EXPECT_EQ(nd.vertex.size(), std::size_t(n + 2) + 2 * (groups - 1));
    std::set<std::uint32_t> at0, at1;
    for (std::size_t c = 0; c < t.corner_vertex.size(); ++c) {
      const std::uint32_t v = t.file_vertex_of(t.corner_vertex[c]);
      if (v == 0) at0.insert(nd.corner_slot[c]);
      if (v == 1) at1.insert(nd.corner_slot[c]);
    }
    EXPECT_EQ(at0.size(), groups);
    EXPECT_EQ(at1.size(), groups);
  }
}
