#include "meshio/normals.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <exception>
#include <limits>
#include <thread>

namespace meshlit {

const char* to_string(FaceNormalMethod m) {
  return m == FaceNormalMethod::newell ? "newell" : "cross";
}
const char* to_string(VertexWeighting w) {
  switch (w) {
    case VertexWeighting::uniform:
      return "uniform";
    case VertexWeighting::area:
      return "area";
    case VertexWeighting::angle:
      return "angle";
    case VertexWeighting::max:
      return "max";
  }
  return "?";
}
bool parse(const std::string& s, FaceNormalMethod& m) {
  if (s == "newell")
    m = FaceNormalMethod::newell;
  else if (s == "cross")
    m = FaceNormalMethod::cross;
  else
    return false;
  return true;
}
bool parse(const std::string& s, VertexWeighting& w) {
  for (VertexWeighting v : {VertexWeighting::uniform, VertexWeighting::area, VertexWeighting::angle,
                            VertexWeighting::max})
    if (s == to_string(v)) {
      w = v;
      return true;
    }
  return false;
}

namespace {
// The extent the table's points span (FaceTable::extent).
double table_extent(ArrayView<Vec3d> points) {
  Vec3d lo(std::numeric_limits<double>::max()), hi(-std::numeric_limits<double>::max());
  for (const Vec3d& p : points) {
    lo.minimize(p);
    hi.maximize(p);
  }
  const double extent = points.empty() ? 0 : (hi - lo).max();
  return extent > 0 && std::isfinite(extent) ? extent : 1;
}
}  // namespace

FaceTable face_table(const Mesh& mesh, bool with_adjacency) {
  FaceTable t;
  const std::size_t nv = mesh.n_vertices(), nf = mesh.n_faces();
  t.points.assign(mesh.points(), mesh.points() + nv);  // OpenMesh keeps them contiguous
  t.extent = table_extent(t.points);

  t.face_start.resize(nf + 1);
  t.corner_vertex.reserve(mesh.n_halfedges() / 2 + 3 * nf / 2);
  std::vector<std::uint32_t> corner_of_halfedge;
  if (with_adjacency) corner_of_halfedge.assign(mesh.n_halfedges(), kNoCorner);
  for (std::size_t f = 0; f < nf; ++f) {
    t.face_start[f] = static_cast<std::uint32_t>(t.corner_vertex.size());
    // The face's halfedge leads into its first vertex, so to-vertices come in the order the
    // face was added (the file's order, which the cross method depends on).
    const Mesh::HalfedgeHandle h0 = mesh.halfedge_handle(Mesh::FaceHandle(int(f)));
    Mesh::HalfedgeHandle h = h0;
    do {
      if (with_adjacency)
        corner_of_halfedge[std::size_t(h.idx())] =
            static_cast<std::uint32_t>(t.corner_vertex.size());
      t.corner_vertex.push_back(static_cast<std::uint32_t>(mesh.to_vertex_handle(h).idx()));
      h = mesh.next_halfedge_handle(h);
    } while (h != h0);
  }
  t.face_start[nf] = static_cast<std::uint32_t>(t.corner_vertex.size());
  if (with_adjacency) {
    t.corner_across.assign(t.corner_vertex.size(), kNoCorner);
    for (std::size_t f = 0; f < nf; ++f) {
      for (auto h : mesh.fh_range(Mesh::FaceHandle(int(f)))) {
        // Corner c sits at to(h); its outgoing edge is next(h), whose opposite leads into
        // c's vertex in the neighbouring face.
        auto opp = mesh.opposite_halfedge_handle(mesh.next_halfedge_handle(h));
        if (mesh.is_boundary(opp)) continue;
        t.corner_across[corner_of_halfedge[std::size_t(h.idx())]] =
            corner_of_halfedge[std::size_t(opp.idx())];
      }
    }
  }
  return t;
}

namespace {
// Whether the reader's record of the faces is the walk's result, without the walk (at 1M
// faces the walk is about 15 ms of pointer chasing).
bool has_record(const LoadedMesh& m) {
  return m.face_start.size() == m.mesh.n_faces() + 1 &&
         m.corner_vertex.size() == m.face_start.back();
}
bool has_copies(const LoadedMesh& m) {
  return m.mesh.n_vertices() > m.file_vertex_count && m.file_vertex.size() == m.mesh.n_vertices();
}
}  // namespace

bool recorded_face_table(const LoadedMesh& m, FaceTableView& out) {
  if (!has_record(m)) return false;
  FaceTableView t;
  t.points = ArrayView<Vec3d>(m.mesh.points(), m.mesh.n_vertices());  // contiguous in OpenMesh
  t.extent = table_extent(t.points);
  t.face_start = m.face_start;
  t.corner_vertex = m.corner_vertex;
  if (has_copies(m)) {
    t.file_vertex = m.file_vertex;
    t.file_vertices = m.file_vertex_count;
  }
  out = t;
  return true;
}

FaceTable face_table(const LoadedMesh& m, bool with_adjacency) {
  // Adjacency needs the half-edges anyway.
  const bool recorded = !with_adjacency && has_record(m);
  FaceTable t;
  if (recorded) {
    t.points.assign(m.mesh.points(), m.mesh.points() + m.mesh.n_vertices());
    t.extent = table_extent(t.points);
    t.face_start = m.face_start;
    t.corner_vertex = m.corner_vertex;
  } else {
    t = face_table(m.mesh, with_adjacency);
  }
  if (has_copies(m)) {
    t.file_vertex = m.file_vertex;
    t.file_vertices = m.file_vertex_count;
  }
  return t;
}

namespace {

template <class T>
using V3 = OpenMesh::VectorT<T, 3>;

template <class T>
V3<T> cast(const Vec3d& v) {
  return V3<T>(T(v[0]), T(v[1]), T(v[2]));
}

double max_abs(const Vec3d& v) {
  return std::max({std::abs(v[0]), std::abs(v[1]), std::abs(v[2])});
}

// (b - a) x (c - a) / s^2, from the two shortest edges of the triangle: the corner opposite
// the longest edge has the best-conditioned pair. At corner k the same vector is
// (p_(k+1) - p_k) x (p_(k-1) - p_k).
template <class T>
[[gnu::always_inline]] inline V3<T> triangle_cross(const Vec3d& a, const Vec3d& b, const Vec3d& c,
                                                   double inv_s) {
  // Scaled first, so that the squared lengths neither underflow nor overflow.
  const Vec3d ab = (b - a) * inv_s, bc = (c - b) * inv_s, ca = (a - c) * inv_s;
  const double lab = ab.sqrnorm(), lbc = bc.sqrnorm(), lca = ca.sqrnorm();
  Vec3d e1, e2;
  if (lbc >= lab && lbc >= lca) {  // corner a
    e1 = ab;
    e2 = -ca;
  } else if (lca >= lab) {  // corner b
    e1 = bc;
    e2 = -ab;
  } else {  // corner c
    e1 = ca;
    e2 = -bc;
  }
  return cast<T>(OpenMesh::cross(e1, e2));
}

// Unnormalized face normal divided by s^2 (s: the polygon's extent, returned).
template <class T>
V3<T> face_cross(const Vec3d* const* p, std::size_t n, FaceNormalMethod method, double& s) {
  s = 0;
  const std::size_t m = method == FaceNormalMethod::cross ? 3 : n;
  for (std::size_t i = 1; i < m; ++i) s = std::max(s, max_abs(*p[i] - *p[0]));
  if (!(s > 0) || !std::isfinite(s)) {
    s = 0;
    return V3<T>(0);
  }
  const double inv_s = 1 / s;
  V3<T> sum = triangle_cross<T>(*p[0], *p[1], *p[2], inv_s);
  for (std::size_t i = 2; i + 1 < m; ++i) sum += triangle_cross<T>(*p[0], *p[i], *p[i + 1], inv_s);
  return sum;
}

template <class T>
V3<T> unit(const V3<T>& v) {
  const T m = std::max({std::abs(v[0]), std::abs(v[1]), std::abs(v[2])});
  if (!(m > 0) || !std::isfinite(m)) return V3<T>(0);
  const V3<T> w = v / m;  // |w| in [1, sqrt 3]: no overflow or underflow in the norm
  return w / w.norm();
}

// Everything about one face the accumulation needs, in double whatever the accumulation
// precision: the unit normal, and the area relative to the mesh extent squared (so the
// weights stay in float's range too).
struct FaceGeom {
  Vec3d n;
  double s = 0;       // the polygon's extent
  double area_w = 0;  // area / extent^2
};

[[gnu::always_inline]] inline FaceGeom face_geom(const FaceTableView& t, std::size_t f,
                                                 FaceNormalMethod method, bool want_area,
                                                 std::vector<const Vec3d*>& scratch,
                                                 bool want_s = false) {
  const std::uint32_t b = t.face_start[f], e = t.face_start[f + 1];
  const std::size_t n = e - b;
  if (n == 3) {
    // Most faces are triangles: the same N without the scaling, while |N|^2 is far from
    // double's limits (else the general path below scales first).
    const Vec3d& p0 = t.points[t.corner_vertex[b]];
    const Vec3d& p1 = t.points[t.corner_vertex[b + 1]];
    const Vec3d& p2 = t.points[t.corner_vertex[b + 2]];
    const Vec3d N = triangle_cross<double>(p0, p1, p2, 1.0);
    const double l2 = N.sqrnorm();
    if (l2 > 1e-280 && l2 < 1e280) {
      FaceGeom g;
      const double len = std::sqrt(l2);
      g.n = N * (1 / len);
      if (want_area) g.area_w = 0.5 * len / (t.extent * t.extent);
      if (want_s) g.s = std::max(max_abs(p1 - p0), max_abs(p2 - p0));
      return g;
    }
  }
  scratch.resize(n);
  for (std::size_t i = 0; i < n; ++i) scratch[i] = &t.points[t.corner_vertex[b + i]];
  FaceGeom g;
  const Vec3d N = face_cross<double>(scratch.data(), n, method, g.s);
  g.n = unit(N);
  if (want_area) {
    double s = g.s;
    Vec3d A = N;
    if (method == FaceNormalMethod::cross && n > 3)
      A = face_cross<double>(scratch.data(), n, FaceNormalMethod::newell, s);
    const double r = s / t.extent;
    g.area_w = 0.5 * double(A.norm()) * r * r;
  }
  return g;
}

}  // namespace

template <class T>
void compute_face_normals(const FaceTableView& t, FaceNormalMethod method,
                          std::vector<typename Normals<T>::Vec>& out) {
  const std::size_t nf = t.face_count();
  out.resize(nf);
  std::vector<const Vec3d*> scratch;
  for (std::size_t f = 0; f < nf; ++f) out[f] = cast<T>(face_geom(t, f, method, false, scratch).n);
}

namespace {

struct UnionFind {
  std::vector<std::uint32_t> parent;
  explicit UnionFind(std::size_t n) : parent(n) {
    for (std::size_t i = 0; i < n; ++i) parent[i] = std::uint32_t(i);
  }
  std::uint32_t find(std::uint32_t x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  }
  void join(std::uint32_t a, std::uint32_t b) {
    a = find(a);
    b = find(b);
    if (a != b) parent[std::max(a, b)] = std::min(a, b);
  }
};

// One face's use of a file edge: the edge as (lower file vertex, higher), and the face's
// corners at those two vertices.
struct EdgeSide {
  std::uint64_t key;
  std::uint32_t low, high;
};

// Up to this many faces on one edge every pair is tested (two is the manifold case); beyond,
// join_edge_sides sorts them about the edge.
constexpr std::size_t kPairwiseSides = 32;

// Joins, at both ends of one edge, the corners of every pair of its k faces that smooth(a, b)
// (on their corners at the lower vertex) accepts, transitively: the union the pairwise loop
// makes, in O(k log k) for the faces of a fin rather than k^2 / 2 tests.
//
// Why that is the same union. smooth() is the arbiter of every join, so nothing is joined that
// the pairwise loop would not join; what has to be shown is that each pair smooth() accepts
// ends up joined. Its decision follows the true angle alpha between the two stored normals up
// to a band: accepted means alpha <= hi, refused means alpha >= lo (derived below from its
// arithmetic). Each normal is a distance r (its elevation) from the plane perpendicular to the
// edge, where it has an azimuth phi; by the triangle inequality on the sphere alpha is within
// r_a + r_b of the circular difference of azimuths. Faces of one edge are planar triangles or
// near enough, so r is tiny; the others ("off-plane", r > kOffPlane: non-planar polygons) are
// tested against every face. The rest, sorted by azimuth, are tested with their successor;
// refused successors are the breaks. An accepted pair not connected along its shorter arc
// has a break (i, i+1) on it, of gap >= lo - r_i - r_(i+1), while the arc is at most
// hi + r_a + r_b: so a lies within W = hi - lo + 4 max r of i, and b within W of i + 1, and
// those pairs are tested at every break (a break joined by then is no break). On a fin the
// windows hold a few faces.
template <class Smooth>
void join_edge_sides(const EdgeSide* s, std::size_t k, const std::vector<Vec3d>& normal,
                     const Vec3d& edge, double limit, double cos_limit, UnionFind& uf,
                     Smooth smooth) {
  auto test = [&](const EdgeSide& a, const EdgeSide& b) {
    if (uf.find(a.low) == uf.find(b.low) && uf.find(a.high) == uf.find(b.high)) return;
    if (smooth(a.low, b.low)) {
      uf.join(a.low, b.low);
      uf.join(a.high, b.high);
    }
  };
  if (k <= kPairwiseSides) {
    for (std::size_t a = 0; a < k; ++a)
      for (std::size_t b = a + 1; b < k; ++b) test(s[a], s[b]);
    return;
  }
  // A degenerate face is smooth with every face: they are all one group then.
  for (std::size_t a = 0; a < k; ++a)
    if (normal[a].sqrnorm() == 0) {
      for (std::size_t b = 0; b < k; ++b)
        if (b != a) test(s[a], s[b]);
      return;
    }
  // An orthonormal frame about the edge (any axis would do for correctness; the edge's makes
  // the elevations tiny).
  Vec3d e = edge;
  const double el = e.norm();
  e = el > 0 && std::isfinite(el) ? e / el : Vec3d(0, 0, 1);
  const int least = std::abs(e[0]) <= std::abs(e[1]) && std::abs(e[0]) <= std::abs(e[2]) ? 0
                    : std::abs(e[1]) <= std::abs(e[2])                                   ? 1
                                                                                         : 2;
  Vec3d axis(0);
  axis[least] = 1;
  const Vec3d e1 = OpenMesh::cross(e, axis).normalized(), e2 = OpenMesh::cross(e, e1);

  constexpr double kOffPlane = 1e-5;  // asin(z) <= 1.001 z below it
  constexpr double kSlack = 1e-9;     // covers the rounding of the frame, atan2, acos, sums
  std::vector<std::pair<double, std::uint32_t>> sorted;  // (azimuth, side)
  std::vector<std::uint32_t> off_plane;
  sorted.reserve(k);
  double norm_error = 0, max_r = 0;
  for (std::size_t a = 0; a < k; ++a) {
    const double len = normal[a].norm();
    norm_error = std::max(norm_error, std::abs(len - 1));
    const Vec3d u = normal[a] / len;
    const double z = std::abs(OpenMesh::dot(u, e));
    if (!(z <= kOffPlane)) {
      off_plane.push_back(std::uint32_t(a));
      continue;
    }
    max_r = std::max(max_r, 1.001 * z + kSlack);
    sorted.emplace_back(std::atan2(OpenMesh::dot(u, e2), OpenMesh::dot(u, e1)), std::uint32_t(a));
  }
  for (const std::uint32_t a : off_plane)
    for (std::size_t b = 0; b < k; ++b)
      if (b != a) test(s[a], s[b]);
  const std::size_t m = sorted.size();
  if (m < 2) return;
  // smooth()'s band. With |n| = 1 +- eps, the dot product it compares is |a||b| cos alpha
  // within 1e-15, and |a||b| is 1 within eta = 2 eps + eps^2: accepted by the dot means
  // cos alpha > cos_limit - 2 eta, refused means < cos_limit + 2 eta; within 1e-9 of the
  // threshold atan2 of the unit vectors decides, alpha against the limit within 1e-15.
  const double eps = norm_error + 1e-15, eta = 2 * eps + eps * eps;
  const double delta = 4 * eta + 1e-13;  // twice the bound, so acos's argument rounds safely
  const double hi = std::max(std::acos(std::max(-1.0, cos_limit - delta)), limit) + kSlack;
  const double lo = std::max(0.0, std::min(std::acos(std::min(1.0, cos_limit + delta)), limit) -
                                      kSlack);
  const double window = hi - lo + 4 * max_r + kSlack;
  std::sort(sorted.begin(), sorted.end());
  std::vector<double> gap(m);  // from sorted[q] to its successor, around the circle
  for (std::size_t q = 0; q + 1 < m; ++q) gap[q] = sorted[q + 1].first - sorted[q].first;
  gap[m - 1] = sorted[0].first + 2 * M_PI - sorted[m - 1].first;
  std::vector<std::size_t> breaks;
  for (std::size_t q = 0; q < m; ++q) {
    const EdgeSide &a = s[sorted[q].second], &b = s[sorted[(q + 1) % m].second];
    if (uf.find(a.low) == uf.find(b.low) && uf.find(a.high) == uf.find(b.high)) continue;
    if (smooth(a.low, b.low)) {
      uf.join(a.low, b.low);
      uf.join(a.high, b.high);
    } else {
      breaks.push_back(q);
    }
  }
  for (const std::size_t q : breaks) {
    // Joined by an earlier window: no longer a break, and joins only ever add.
    const EdgeSide &i = s[sorted[q].second], &i1 = s[sorted[(q + 1) % m].second];
    if (uf.find(i.low) == uf.find(i1.low) && uf.find(i.high) == uf.find(i1.high)) continue;
    double left = 0;
    for (std::size_t i = 0, a = q; i < m && left <= window;
         ++i, a = (a + m - 1) % m, left += gap[a]) {
      double right = 0;
      for (std::size_t j = 0, b = (q + 1) % m; j < m && right <= window;
           ++j, right += gap[b], b = (b + 1) % m)
        if (a != b) test(s[sorted[a].second], s[sorted[b].second]);
    }
  }
}

// Assigns corner_slot/slot_vertex: corners at one file vertex that are connected across edges
// whose faces' normals differ by at most the crease angle share a slot. `corner_file` is each
// corner's file vertex (t.corner_vertex itself when the table has no copies).
template <class T>
void crease_slots(const FaceTableView& t, const std::uint32_t* corner_file, double crease_degrees,
                  Normals<T>& out) {
  const std::size_t nc = t.corner_vertex.size(), nfv = t.file_vertex_count();
  const double limit = crease_degrees * M_PI / 180;
  std::vector<std::uint32_t> corner_face(nc);
  for (std::size_t f = 0; f < t.face_count(); ++f)
    for (std::uint32_t c = t.face_start[f]; c < t.face_start[f + 1]; ++c)
      corner_face[c] = std::uint32_t(f);
  // Smooth when the angle is at most the limit. The dot product of the unit normals decides
  // all but the pairs within 1e-9 of the threshold, which atan2 decides exactly.
  const double cos_limit = std::cos(limit);
  auto smooth = [&](std::uint32_t c, std::uint32_t o) {
    const auto& fa = out.face[corner_face[c]];
    const auto& fb = out.face[corner_face[o]];
    const Vec3d a(fa[0], fa[1], fa[2]), b(fb[0], fb[1], fb[2]);
    if (a.sqrnorm() == 0 || b.sqrnorm() == 0) return true;  // a degenerate face joins
    const double d = OpenMesh::dot(a, b);
    if (d > cos_limit + 1e-9) return true;
    if (d < cos_limit - 1e-9) return false;
    return angle_between(a, b) <= limit;
  };
  UnionFind uf(nc);
  if (t.file_vertex.empty()) {
    // The mesh's edges are the file's. Each corner names its neighbour at its own vertex
    // across its outgoing edge; the corner at the edge's other end is named from the
    // neighbouring face's side, so one pass sees every pair once.
    for (std::uint32_t c = 0; c < nc; ++c) {
      const std::uint32_t o = t.corner_across[c];
      if (o != kNoCorner && smooth(c, o)) uf.join(c, o);
    }
  } else {
    // The file's edges: every face's edges as pairs of file vertices, sorted so that the faces
    // on one edge (two, or more on a non-manifold edge, in either direction) come together.
    // Each pair of them that is smooth joins its corners at both ends of the edge.
    std::vector<EdgeSide> sides(nc);
    for (std::size_t f = 0; f < t.face_count(); ++f) {
      const std::uint32_t b = t.face_start[f], e = t.face_start[f + 1];
      for (std::uint32_t c = b; c < e; ++c) {
        const std::uint32_t n = c + 1 == e ? b : c + 1;
        const std::uint32_t u = corner_file[c], w = corner_file[n];
        sides[c] = u < w ? EdgeSide{(std::uint64_t(u) << 32) | w, c, n}
                         : EdgeSide{(std::uint64_t(w) << 32) | u, n, c};
      }
    }
    std::sort(sides.begin(), sides.end(),
              [](const EdgeSide& a, const EdgeSide& b) { return a.key < b.key; });
    std::vector<Vec3d> normal;
    for (std::size_t i = 0; i < nc;) {
      std::size_t j = i + 1;
      while (j < nc && sides[j].key == sides[i].key) ++j;
      const std::size_t k = j - i;
      Vec3d edge(0);
      if (k > kPairwiseSides) {
        normal.resize(k);
        for (std::size_t a = 0; a < k; ++a) {
          const auto& n = out.face[corner_face[sides[i + a].low]];
          normal[a] = Vec3d(n[0], n[1], n[2]);
        }
        // A copy sits where its file vertex does: the mesh's points give the file's edge.
        edge = t.points[t.corner_vertex[sides[i].high]] - t.points[t.corner_vertex[sides[i].low]];
      }
      join_edge_sides(&sides[i], k, normal, edge, limit, cos_limit, uf, smooth);
      i = j;
    }
  }
  out.corner_slot.assign(nc, kNoCorner);
  out.slot_vertex.resize(nfv);
  for (std::size_t v = 0; v < nfv; ++v) out.slot_vertex[v] = std::uint32_t(v);
  std::vector<std::uint32_t> root_slot(nc, kNoCorner);
  std::vector<char> vertex_used(nfv, 0);
  for (std::uint32_t c = 0; c < nc; ++c) {
    const std::uint32_t r = uf.find(c);
    if (root_slot[r] == kNoCorner) {
      const std::uint32_t v = corner_file[c];
      if (!vertex_used[v]) {
        vertex_used[v] = 1;
        root_slot[r] = v;
      } else {
        root_slot[r] = std::uint32_t(out.slot_vertex.size());
        out.slot_vertex.push_back(v);
      }
    }
    out.corner_slot[c] = root_slot[r];
  }
}

}  // namespace

namespace {
// Runs `here` on this thread and `there` on a second one, and returns when both are done; an
// exception from either (bad_alloc, in practice) comes out here once both have stopped, rather
// than ending the process as one leaving a std::thread would.
template <class A, class B>
void in_parallel(A&& here, B&& there) {
  std::exception_ptr failed_there;
  std::thread second([&] {
    try {
      there();
    } catch (...) {
      failed_there = std::current_exception();
    }
  });
  try {
    here();
  } catch (...) {
    second.join();
    throw;
  }
  second.join();
  if (failed_there) std::rethrow_exception(failed_there);
}
}  // namespace

template <class T>
void compute_normals(const FaceTableView& t, const NormalOptions& o, Normals<T>& out) {
  using Vec = V3<T>;
  const std::size_t nf = t.face_count(), nv = t.vertex_count();
  const bool creases = o.crease_angle_degrees < 180;
  // Copies of file vertices (rare): sums are taken per file vertex, through each corner's
  // file vertex. Without copies the corners' mesh vertices are the file's: nothing extra.
  const bool copies = !t.file_vertex.empty();
  const std::size_t nfv = t.file_vertex_count();
  std::vector<std::uint32_t> corner_file;
  if (copies) {
    corner_file.resize(t.corner_vertex.size());
    for (std::size_t c = 0; c < corner_file.size(); ++c)
      corner_file[c] = t.file_vertex[t.corner_vertex[c]];
  }
  const std::uint32_t* file_of_corner = copies ? corner_file.data() : t.corner_vertex.data();
  assert(!creases || t.corner_across.size() == t.corner_vertex.size() ||
         !"compute_normals: creases need face_table(mesh, with_adjacency = true)");
  const bool want_area = o.weighting == VertexWeighting::area;
  const bool want_s = o.weighting == VertexWeighting::angle || o.weighting == VertexWeighting::max;
  // Creases test the face normals before any sum, so they are kept then in any case.
  const bool keep_faces = o.face_normals || creases;
  out.face.resize(keep_faces ? nf : 0);
  out.corner_slot.clear();
  out.slot_vertex.clear();

  std::vector<const Vec3d*> scratch;
  std::vector<double> area_w;
  if (creases) {
    // The crease test needs every face normal before any vertex sum.
    if (want_area) area_w.resize(nf);
    for (std::size_t f = 0; f < nf; ++f) {
      const FaceGeom g = face_geom(t, f, o.face, want_area, scratch);
      out.face[f] = cast<T>(g.n);
      if (want_area) area_w[f] = g.area_w;
    }
    crease_slots(t, file_of_corner, o.crease_angle_degrees, out);
  }
  // Without creases the sums are per file vertex (the mesh's vertices when there are no
  // copies); the copies take their file vertex's normal at the end.
  const std::size_t slots = creases ? out.slot_vertex.size() : nfv;
  const std::uint32_t* target = creases ? out.corner_slot.data() : file_of_corner;

  // Per slot, in T: the weighted sum (summed in place in out.vertex, which the normalization
  // then turns into the normal) and the sum of |weights| (for the cancellation test). Each
  // face's contributions are computed in double and rounded once, when added. The weight sums
  // are the one per-slot array of its own: at 1M faces a separate 16 MB accumulator of four
  // lanes cost about 4 ms more, mostly in page faults.
  // With two threads (no creases), the second takes the second half of the faces into sums of
  // its own, and the normalization adds them: faces are split by index, so the result does
  // not depend on timing, only on the thread count.
  const int threads = creases ? 1 : std::max(1, std::min(o.threads, 2));
  std::vector<Vec> sum2;
  std::vector<T> weight, weight2;
  // The common case on its own: uniform weights, no creases, triangles only (faces have 3
  // corners or more, so 3 a face on average means 3 each). The same arithmetic as the general
  // loop, without the per-face dispatch and without the weight sums: with uniform weights a
  // vertex's weight is the count of its faces of non-zero normal, which only the cancellation
  // test needs, and only for the few sums small enough to be in doubt (counted afterwards).
  const bool uniform_triangles = !creases && o.weighting == VertexWeighting::uniform &&
                                 t.face_start[nf] == 3 * nf;

  // Slots a corner of non-zero face normal reached with weight 0 (angle and Max weights: a
  // zero-length edge, a corner angle that rounds to 0, a straight corner under Max): where
  // all of a slot's corners are such, its sum is 0 and it falls back as a cancelled one.
  auto run_faces = [&](std::size_t f_begin, std::size_t f_end, std::vector<Vec>& sums,
                       std::vector<T>& weights, std::vector<std::uint32_t>& unweighted) {
    // Zeroed in the thread that fills them: their pages fault in there.
    sums.assign(slots, Vec(0));
    if (!uniform_triangles) weights.assign(slots, T(0));
    Vec* const sum = sums.data();
    T* const wsum = weights.data();
    std::vector<const Vec3d*> scratch;
    auto add = [&](std::uint32_t c, const Vec3d& v, double w_abs) {
      const std::uint32_t i = target[c];
      Vec& a = sum[i];
      a[0] += T(v[0]);
      a[1] += T(v[1]);
      a[2] += T(v[2]);
      wsum[i] += T(w_abs);
    };
    if (uniform_triangles) {
      const Vec3d* const P = t.points.data();
      const std::uint32_t* const cv = t.corner_vertex.data();
      for (std::size_t f = f_begin; f < f_end; ++f) {
        const std::size_t b = 3 * f;
        const std::uint32_t i0 = cv[b], i1 = cv[b + 1], i2 = cv[b + 2];
        const Vec3d N = triangle_cross<double>(P[i0], P[i1], P[i2], 1.0);
        const double l2 = N.sqrnorm();
        const Vec3d n = l2 > 1e-280 && l2 < 1e280
                            ? N * (1 / std::sqrt(l2))
                            : face_geom(t, f, o.face, false, scratch).n;  // scaled first
        if (keep_faces) out.face[f] = cast<T>(n);
        for (const std::uint32_t i : {target[b], target[b + 1], target[b + 2]}) {
          Vec& a = sum[i];
          a[0] += T(n[0]);
          a[1] += T(n[1]);
          a[2] += T(n[2]);
        }
      }
      return;
    }
    for (std::size_t f = f_begin; f < f_end; ++f) {
      const std::uint32_t b = t.face_start[f], e = t.face_start[f + 1];
      Vec3d n;
      double aw = 1, s = 0;
      if (creases) {
        const Vec& nt = out.face[f];
        n = Vec3d(double(nt[0]), double(nt[1]), double(nt[2]));
        if (want_area) aw = area_w[f];
        for (std::uint32_t c = b + 1; c < e; ++c)
          s = std::max(s, max_abs(t.points[t.corner_vertex[c]] - t.points[t.corner_vertex[b]]));
      } else {
        const FaceGeom g = face_geom(t, f, o.face, want_area, scratch, want_s);
        n = g.n;
        if (keep_faces) out.face[f] = cast<T>(n);
        aw = g.area_w;
        s = g.s;
      }
      switch (o.weighting) {
        case VertexWeighting::uniform: {
          const double w = n.sqrnorm() > 0 ? 1 : 0;
          for (std::uint32_t c = b; c < e; ++c) add(c, n, w);
          break;
        }
        case VertexWeighting::area: {
          const Vec3d wn = n * aw;
          for (std::uint32_t c = b; c < e; ++c) add(c, wn, aw);
          break;
        }
        case VertexWeighting::angle:
        case VertexWeighting::max: {
          if (!(s > 0)) break;  // all corners coincide: no angle, no weight
          if (e - b == 3 && o.weighting == VertexWeighting::angle) {
            // A triangle's corners share |e1 x e2| (twice its area) and their angles sum to pi:
            // two atan2 calls, and the smallest angle (opposite the shortest edge) by
            // difference, where its absolute error (a few 1e-16) is smallest in effect.
            const double inv_s = 1 / s;
            const Vec3d& p0 = t.points[t.corner_vertex[b]];
            const Vec3d& p1 = t.points[t.corner_vertex[b + 1]];
            const Vec3d& p2 = t.points[t.corner_vertex[b + 2]];
            const Vec3d d01 = (p1 - p0) * inv_s, d12 = (p2 - p1) * inv_s, d20 = (p0 - p2) * inv_s;
            const double twice_area = OpenMesh::cross(d01, d12).norm();
            if (n.sqrnorm() == 0) break;
            if (!(twice_area > 0)) {
              for (std::uint32_t c = b; c < e; ++c) unweighted.push_back(target[c]);
              break;
            }
            const double l01 = d01.sqrnorm(), l12 = d12.sqrnorm(), l20 = d20.sqrnorm();
            // cos parts at corners 0, 1, 2: e1 . e2 = (p_next - p) . (p_prev - p)
            const double dot0 = -OpenMesh::dot(d01, d20), dot1 = -OpenMesh::dot(d12, d01),
                         dot2 = -OpenMesh::dot(d20, d12);
            double a0, a1, a2;
            if (l12 <= l01 && l12 <= l20) {  // corner 0 is the smallest
              a1 = std::atan2(twice_area, dot1);
              a2 = std::atan2(twice_area, dot2);
              a0 = std::max(0.0, M_PI - a1 - a2);
            } else if (l20 <= l01) {  // corner 1
              a0 = std::atan2(twice_area, dot0);
              a2 = std::atan2(twice_area, dot2);
              a1 = std::max(0.0, M_PI - a0 - a2);
            } else {  // corner 2
              a0 = std::atan2(twice_area, dot0);
              a1 = std::atan2(twice_area, dot1);
              a2 = std::max(0.0, M_PI - a0 - a1);
            }
            add(b, n * a0, a0);
            add(b + 1, n * a1, a1);
            add(b + 2, n * a2, a2);
            if (!(a0 > 0 && a1 > 0 && a2 > 0))
              for (std::uint32_t c = b; c < e; ++c) unweighted.push_back(target[c]);
            break;
          }
          const double inv_s = 1 / s;
          const double r = t.extent * inv_s;
          const double max_scale = r * r;  // Max's weights scale as 1/length^2
          for (std::uint32_t c = b; c < e; ++c) {
            const std::uint32_t cp = c == b ? e - 1 : c - 1, cn = c + 1 == e ? b : c + 1;
            const Vec3d& p = t.points[t.corner_vertex[c]];
            const Vec3d e1 = (t.points[t.corner_vertex[cn]] - p) * inv_s;
            const Vec3d e2 = (t.points[t.corner_vertex[cp]] - p) * inv_s;
            const Vec3d x = OpenMesh::cross(e1, e2);
            if (o.weighting == VertexWeighting::angle) {
              double angle = std::atan2(x.norm(), OpenMesh::dot(e1, e2));
              if (e - b > 3 && OpenMesh::dot(x, n) < 0) angle = 2 * M_PI - angle;  // reflex
              if (n.sqrnorm() > 0) add(c, n * angle, angle);
              if (n.sqrnorm() > 0 && !(angle > 0)) unweighted.push_back(target[c]);
            } else {
              const double d = e1.sqrnorm() * e2.sqrnorm();
              double w = 0;
              if (d > 0) {
                w = max_scale / d;
                add(c, x * w, x.norm() * w);
              }
              if (n.sqrnorm() > 0 && !(x.norm() * w > 0)) unweighted.push_back(target[c]);
            }
          }
          break;
        }
      }
    }
  };
  // Normalizes slots [i_begin, i_end) in place, adding the second thread's sums; lists the
  // slots whose sums cancelled (rare: a folded sheet). Without weight sums (uniform_triangles)
  // a weight is at most the corner count, and a sum too small to pass the test with that
  // bound is left summed in place and listed as in doubt, for its weight to be counted.
  // A sum of weight w made unit, or the zero vector where it is zero or cancels
  // (|sum| <= 64 eps w).
  auto settled = [](const Vec& sum, T w) {
    const T tiny = 64 * std::numeric_limits<T>::epsilon();
    const T l2 = sum.sqrnorm();
    // Sums are of unit vectors times weights of order 1, so |sum|^2 is almost always well
    // inside T's range; unit() rescales the rest.
    const bool in_range = l2 > std::numeric_limits<T>::min() * T(1e8) &&
                          l2 < std::numeric_limits<T>::max() * T(1e-8);
    const Vec u = in_range ? sum * (T(1) / std::sqrt(l2)) : unit(sum);
    return u.sqrnorm() > 0 && !(std::sqrt(l2) <= tiny * w) ? u : Vec(0);
  };
  auto finish = [&](std::size_t i_begin, std::size_t i_end, std::vector<std::uint32_t>& cancelled,
                    std::vector<std::uint32_t>& in_doubt) {
    const T w_bound = T(2) * T(t.corner_vertex.size());  // twice, against its rounding to T
    for (std::size_t i = i_begin; i < i_end; ++i) {
      Vec sum = out.vertex[i];
      T w = uniform_triangles ? w_bound : weight[i];
      if (!sum2.empty()) {
        sum += sum2[i];
        if (!uniform_triangles) w += weight2[i];
      }
      const Vec u = settled(sum, w);
      if (u.sqrnorm() > 0) {
        out.vertex[i] = u;
      } else if (uniform_triangles) {
        out.vertex[i] = sum;
        in_doubt.push_back(std::uint32_t(i));
      } else {
        out.vertex[i] = Vec(0);
        if (w > 0) cancelled.push_back(std::uint32_t(i));
      }
    }
  };
  std::vector<const Vec3d*> scratch2;
  auto face_normal = [&](std::size_t f) {
    return keep_faces ? out.face[f] : cast<T>(face_geom(t, f, o.face, false, scratch2).n);
  };
  std::vector<std::uint32_t> cancelled, in_doubt, unweighted, unweighted2;
  if (threads == 2) {
    // Allocated here, filled (and so faulted in) there: memory a thread allocates goes back
    // to that thread's malloc arena, where the main thread's next arrays cannot reuse it.
    sum2.reserve(slots);
    if (!uniform_triangles) weight2.reserve(slots);
    in_parallel([&] { run_faces(0, nf / 2, out.vertex, weight, unweighted); },
                [&] { run_faces(nf / 2, nf, sum2, weight2, unweighted2); });
    std::vector<std::uint32_t> cancelled2, in_doubt2;
    in_parallel([&] { finish(0, slots / 2, cancelled, in_doubt); },
                [&] { finish(slots / 2, slots, cancelled2, in_doubt2); });
    cancelled.insert(cancelled.end(), cancelled2.begin(), cancelled2.end());
    in_doubt.insert(in_doubt.end(), in_doubt2.begin(), in_doubt2.end());
  } else {
    run_faces(0, nf, out.vertex, weight, unweighted);
    finish(0, slots, cancelled, in_doubt);
  }
  unweighted.insert(unweighted.end(), unweighted2.begin(), unweighted2.end());
  for (const std::uint32_t i : unweighted)
    if (out.vertex[i].sqrnorm() == 0) cancelled.push_back(i);  // no corner of weight > 0
  if (!in_doubt.empty()) {
    // Their weights, counted: the faces of non-zero normal at each (as the sums would have
    // had them), then the test again with the true weight.
    std::vector<T> count(slots, T(0));
    std::vector<char> doubt(slots, 0);
    for (const std::uint32_t i : in_doubt) doubt[i] = 1;
    for (std::size_t f = 0; f < nf; ++f) {
      const std::size_t b = 3 * f;
      if (!doubt[target[b]] && !doubt[target[b + 1]] && !doubt[target[b + 2]]) continue;
      if (face_normal(f).sqrnorm() == 0) continue;
      for (std::size_t c = b; c < b + 3; ++c) count[target[c]] += T(1);
    }
    for (const std::uint32_t i : in_doubt) {
      out.vertex[i] = settled(out.vertex[i], count[i]);
      if (out.vertex[i].sqrnorm() == 0 && count[i] > 0) cancelled.push_back(i);
    }
  }
  if (!cancelled.empty()) {
    // Cancelled sums: the unit normal of the heaviest incident face (the first on ties).
    std::vector<char> fallback(slots, 0);
    for (const std::uint32_t i : cancelled) fallback[i] = 1;
    std::vector<T> best(slots, T(-1));
    for (std::size_t f = 0; f < nf; ++f) {
      bool touches = false;
      for (std::uint32_t c = t.face_start[f]; c < t.face_start[f + 1]; ++c)
        touches = touches || fallback[target[c]];
      if (!touches) continue;
      const Vec n = face_normal(f);
      if (n.sqrnorm() == 0) continue;
      T w = 1;
      if (want_area) w = T(creases ? area_w[f] : face_geom(t, f, o.face, true, scratch).area_w);
      for (std::uint32_t c = t.face_start[f]; c < t.face_start[f + 1]; ++c) {
        const std::uint32_t i = target[c];
        if (fallback[i] && w > best[i]) {
          best[i] = w;
          out.vertex[i] = n;
        }
      }
    }
  }
  if (copies && !creases) {
    out.vertex.resize(nv);
    for (std::size_t v = nfv; v < nv; ++v) out.vertex[v] = out.vertex[t.file_vertex[v]];
  }
}

template void compute_face_normals<float>(const FaceTableView&, FaceNormalMethod, std::vector<Vec3f>&);
template void compute_face_normals<double>(const FaceTableView&, FaceNormalMethod, std::vector<Vec3d>&);
template void compute_normals<float>(const FaceTableView&, const NormalOptions&, Normals<float>&);
template void compute_normals<double>(const FaceTableView&, const NormalOptions&, Normals<double>&);

Vec3d newell_normal(const Vec3d* p, std::size_t n) {
  assert(n >= 3 && "newell_normal: a polygon needs 3 points");
  std::vector<const Vec3d*> q(n);
  for (std::size_t i = 0; i < n; ++i) q[i] = &p[i];
  double s;
  return face_cross<double>(q.data(), n, FaceNormalMethod::newell, s);
}

Vec3d cross_normal(const Vec3d* p, std::size_t n) {
  assert(n >= 3 && "cross_normal: a polygon needs 3 points");
  (void)n;
  const Vec3d* q[3] = {&p[0], &p[1], &p[2]};
  double s;
  return face_cross<double>(q, 3, FaceNormalMethod::cross, s);
}

Vec3d unit_or_zero(const Vec3d& v) {
  return unit(v);
}

double angle_between(const Vec3d& a, const Vec3d& b) {
  const Vec3d ua = unit(a), ub = unit(b);
  if (ua.sqrnorm() == 0 || ub.sqrnorm() == 0) return 0;
  return std::atan2(OpenMesh::cross(ua, ub).norm(), OpenMesh::dot(ua, ub));
}

}  // namespace meshlit
