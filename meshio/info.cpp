#include "meshio/info.hpp"

#include <algorithm>
#include <cmath>

#include "meshio/normals.hpp"

namespace meshlit {

MeshInfo mesh_info(const LoadedMesh& lm) {
  const Mesh& mesh = lm.mesh;
  MeshInfo info;
  info.vertices = lm.file_vertex_count;
  info.faces = mesh.n_faces();
  const FaceTable t = face_table(mesh);
  info.corners = t.corner_vertex.size();

  if (lm.file_vertex_count) {
    info.bounds_min = info.bounds_max = t.points[0];
    for (std::size_t v = 0; v < lm.file_vertex_count; ++v) {
      info.bounds_min.minimize(t.points[v]);
      info.bounds_max.maximize(t.points[v]);
    }
  }

  // Every face's edges as pairs of the file's vertices (copies made by the loader are the
  // vertex they copy), sorted so that the faces on one edge come together.
  struct Side {
    std::uint64_t key;        // (lower file vertex, higher)
    std::uint32_t low, high;  // this face's corners at them
    bool forward;             // traversed from the lower vertex to the higher
  };
  const std::size_t nc = t.corner_vertex.size();
  std::vector<Side> sides(nc);
  std::vector<char> used(lm.file_vertex_count, 0);
  std::vector<Vec3d> poly;
  for (std::size_t f = 0; f < t.face_count(); ++f) {
    const std::uint32_t b = t.face_start[f], e = t.face_start[f + 1];
    ++info.polygon_sizes[e - b];
    poly.clear();
    for (std::uint32_t c = b; c < e; ++c) {
      const std::uint32_t n = c + 1 == e ? b : c + 1;
      const std::uint32_t u = lm.file_vertex[t.corner_vertex[c]];
      const std::uint32_t w = lm.file_vertex[t.corner_vertex[n]];
      used[u] = 1;
      sides[c] = u < w ? Side{(std::uint64_t(u) << 32) | w, c, n, true}
                       : Side{(std::uint64_t(w) << 32) | u, n, c, false};
      poly.push_back(t.points[t.corner_vertex[c]]);
    }
    const Vec3d nn = unit_or_zero(newell_normal(poly.data(), poly.size()));
    const long long file_face = lm.file_face[f];
    if (nn.sqrnorm() == 0) {
      if (info.degenerate_faces++ == 0) info.first_degenerate_face = file_face;
      continue;
    }
    const Vec3d ncross = unit_or_zero(cross_normal(poly.data(), poly.size()));
    const double deg = ncross.sqrnorm() == 0 ? 180.0 : angle_between(nn, ncross) * 180 / M_PI;
    if (deg > 1) ++info.faces_over_1_degree;
    if (deg > info.max_newell_cross_degrees) {
      info.max_newell_cross_degrees = deg;
      info.max_newell_cross_face = file_face;
    }
  }
  std::sort(sides.begin(), sides.end(), [](const Side& a, const Side& b) { return a.key < b.key; });

  // Fans: the corners at a file vertex, joined where their faces share an edge at it (in any
  // direction, any number of faces). A vertex whose corners make more than one fan is
  // non-manifold (a bowtie, two cones tip to tip).
  std::vector<std::uint32_t> parent(nc);
  for (std::uint32_t c = 0; c < nc; ++c) parent[c] = c;
  auto find = [&](std::uint32_t x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };
  auto join = [&](std::uint32_t a, std::uint32_t b) {
    a = find(a);
    b = find(b);
    if (a != b) parent[std::max(a, b)] = std::min(a, b);
  };
  for (std::size_t i = 0; i < nc;) {
    std::size_t j = i + 1;
    std::uint32_t forward = sides[i].forward;
    for (; j < nc && sides[j].key == sides[i].key; ++j) {
      forward += sides[j].forward;
      join(sides[i].low, sides[j].low);
      join(sides[i].high, sides[j].high);
    }
    const std::size_t n = j - i, backward = n - forward;
    ++info.edges;
    if (n == 1) ++info.boundary_edges;
    if (n > 2) ++info.non_manifold_edges;
    if (n == 2 && (forward == 2 || backward == 2)) ++info.flipped_edges;
    i = j;
  }
  for (std::size_t v = 0; v < lm.file_vertex_count; ++v)
    if (!used[v]) ++info.isolated_vertices;

  std::vector<std::uint32_t> first_fan(lm.file_vertex_count, kNoCorner);
  std::vector<char> non_manifold(lm.file_vertex_count, 0);
  for (std::uint32_t c = 0; c < nc; ++c) {
    const std::uint32_t v = lm.file_vertex[t.corner_vertex[c]], r = find(c);
    if (first_fan[v] == kNoCorner)
      first_fan[v] = r;
    else if (first_fan[v] != r)
      non_manifold[v] = 1;
  }
  for (char c : non_manifold) info.non_manifold_vertices += c;
  return info;
}

}  // namespace meshlit
