#include "meshio/bulk_build.hpp"

#include <cassert>
#include <limits>

namespace meshlit::detail {

namespace {
constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();
}

bool build_connectivity(Mesh& mesh, const std::vector<std::uint32_t>& face_start,
                        const std::vector<std::uint32_t>& corner_vertex) {
  assert(mesh.n_edges() == 0 && mesh.n_faces() == 0 && !face_start.empty());
  const std::size_t nf = face_start.size() - 1, nc = corner_vertex.size(), nv = mesh.n_vertices();
  // OpenMesh's handles are ints, and there are at most nc edges, 2nc halfedges.
  if (nc >= (std::size_t(1) << 30) || nv >= (std::size_t(1) << 30)) return false;
  const std::uint32_t* cv = corner_vertex.data();
  const std::uint32_t* fs = face_start.data();
  // Every pass walks the faces, corner c to its successor n: no table of successors. Fresh
  // memory costs as much as the work here (its first touch faults a page in per 4 KiB), so
  // the arrays are few and reused.
  auto each_corner = [&](auto&& visit) {
    for (std::uint32_t f = 0; f < nf; ++f) {
      const std::uint32_t s = fs[f], e = fs[f + 1];
      assert(e - s >= 3);
      for (std::uint32_t c = s; c < e; ++c) visit(f, c, c + 1 < e ? c + 1 : s);
    }
  };

  // Each corner's edge (its vertex to the next corner's), bucketed by one of its two vertices,
  // the corners of a bucket in list order: bucket v is [start[v], start[v + 1]) once filled
  // from the back. The key is the end with fewer corners (the lower index of two equal), so
  // that a vertex many faces share (the apex of a fan of 10^5 triangles) does not gather all
  // its edges in one bucket that each of them would search: every search is then no longer
  // than the smaller fan of the edge's two ends, as add_face's own search of a fan is.
  std::vector<std::uint32_t> corners_at(nv, 0);
  for (std::size_t c = 0; c < nc; ++c) ++corners_at[cv[c]];
  const std::uint32_t* fan = corners_at.data();
  auto key = [fan](std::uint32_t a, std::uint32_t b) {
    return fan[a] < fan[b] || (fan[a] == fan[b] && a < b) ? a : b;
  };
  std::vector<std::uint32_t> start(nv + 1, 0);
  each_corner([&](std::uint32_t, std::uint32_t c, std::uint32_t n) { ++start[key(cv[c], cv[n])]; });
  for (std::size_t v = 1; v < nv; ++v) start[v] += start[v - 1];  // each bucket's end
  start[nv] = std::uint32_t(nc);
  std::vector<std::uint32_t> bucket_other(nc), bucket_corner(nc);
  for (std::uint32_t f = std::uint32_t(nf); f-- > 0;) {
    const std::uint32_t s = fs[f], e = fs[f + 1];
    for (std::uint32_t c = e; c-- > s;) {
      const std::uint32_t a = cv[c], b = cv[c + 1 < e ? c + 1 : s], k = key(a, b);
      const std::uint32_t at = --start[k];
      bucket_other[at] = k == a ? b : a;
      bucket_corner[at] = c;
    }
  }

  // Each corner's halfedge: 2e where its face is the first to use edge e, 2e + 1 for the
  // second; a third face, or a second running the same way, is not clean.
  // The first unclean edge ends the pass, and a search ends at an edge's third use: K faces on
  // one edge (a fin, a face repeated K times) would otherwise search their bucket of K, K times.
  std::vector<std::uint32_t> corner_halfedge(nc);
  std::uint32_t edges = 0;
  for (std::uint32_t f = 0; f < nf; ++f) {
    const std::uint32_t s = fs[f], e = fs[f + 1];
    for (std::uint32_t c = s; c < e; ++c) {
      const std::uint32_t a = cv[c], b = cv[c + 1 < e ? c + 1 : s], k = key(a, b),
                          other = k == a ? b : a;
      std::uint32_t first = kNone, uses = 0;
      for (std::uint32_t i = start[k]; i < start[k + 1] && uses < 3; ++i)
        if (bucket_other[i] == other) {
          if (first == kNone) first = bucket_corner[i];
          ++uses;
        }
      if (uses > 2) return false;
      if (first == c) {
        corner_halfedge[c] = 2 * edges++;
      } else {
        if (cv[first] == a) return false;  // both faces run a -> b: one of them is flipped
        corner_halfedge[c] = corner_halfedge[first] ^ 1u;
      }
    }
  }

  // The halfedges, straight into OpenMesh's arrays; a bucket array becomes a per-vertex one.
  mesh.resize(nv, edges, nf);
  auto refuse = [&] {
    mesh.resize(nv, 0, 0);
    return false;
  };
  using HH = OpenMesh::HalfedgeHandle;
  using VH = OpenMesh::VertexHandle;
  bucket_other = {};
  std::vector<std::uint32_t> last_corner = std::move(bucket_corner);
  last_corner.assign(nv, kNone);
  each_corner([&](std::uint32_t f, std::uint32_t c, std::uint32_t n) {
    const HH h{int(corner_halfedge[c])};
    mesh.set_vertex_handle(h, VH(int(cv[n])));
    mesh.set_vertex_handle(HH(h.idx() ^ 1), VH(int(cv[c])));
    mesh.set_face_handle(h, OpenMesh::FaceHandle(int(f)));
    mesh.set_next_halfedge_handle(h, HH(int(corner_halfedge[n])));
    last_corner[cv[c]] = c;
  });
  for (std::uint32_t f = 0; f < nf; ++f)
    mesh.set_halfedge_handle(OpenMesh::FaceHandle(int(f)), HH(int(corner_halfedge[fs[f + 1] - 1])));

  // The boundary: a vertex with two halfedges leaving it along it has two gaps.
  // Each corner is one halfedge with a face: the rest are the boundary, and a closed mesh,
  // having none, skips the two passes over all halfedges.
  const std::size_t nh = 2 * std::size_t(edges);
  const bool has_boundary = nh > nc;
  std::vector<std::uint32_t> boundary_out = std::move(start);
  boundary_out.assign(nv, kNone);
  for (std::uint32_t h = 0; has_boundary && h < nh; ++h)
    if (!mesh.face_handle(HH(int(h))).is_valid()) {
      std::uint32_t& out = boundary_out[mesh.to_vertex_handle(HH(int(h ^ 1u))).idx()];
      if (out != kNone) return refuse();
      out = h;
    }
  for (std::uint32_t h = 0; has_boundary && h < nh; ++h)
    if (!mesh.face_handle(HH(int(h))).is_valid()) {
      const std::uint32_t out = boundary_out[mesh.to_vertex_handle(HH(int(h))).idx()];
      if (out == kNone) return refuse();
      mesh.set_next_halfedge_handle(HH(int(h)), HH(int(out)));
    }
  // One fan at each vertex: turning about it (next of the opposite) from its boundary, or from
  // any of its faces, meets all its faces before coming back.
  for (std::uint32_t v = 0; v < nv; ++v) {
    if (!corners_at[v]) continue;
    const HH first(int(boundary_out[v] != kNone ? boundary_out[v]
                                                : corner_halfedge[last_corner[v]]));
    HH h = first;
    std::uint32_t met = 0;
    do {
      met += mesh.face_handle(h).is_valid();
      if (met > corners_at[v]) return refuse();
      h = mesh.next_halfedge_handle(mesh.opposite_halfedge_handle(h));
    } while (h != first);
    if (met != corners_at[v]) return refuse();
  }
  for (std::uint32_t v = 0; v < nv; ++v)
    if (corners_at[v])
      mesh.set_halfedge_handle(VH(int(v)), HH(int(boundary_out[v] != kNone
                                                      ? boundary_out[v]
                                                      : corner_halfedge[last_corner[v]])));
  return true;
}

}  // namespace meshlit::detail
