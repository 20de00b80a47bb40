#include "meshio/info.hpp"

#include <algorithm>
#include <cmath>

#include "meshio/normals.hpp"
#include "meshio/orient.hpp"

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
  std::vector<std::uint32_t> corner_face(nc);
  std::vector<double> face_area(t.face_count());
  for (std::size_t f = 0; f < t.face_count(); ++f) {
    const std::uint32_t b = t.face_start[f], e = t.face_start[f + 1];
    ++info.polygon_sizes[e - b];
    poly.clear();
    // Area: |N| / 2 with Newell's N, summed as the fan triangles from the first vertex in
    // coordinates relative to it (exact in real arithmetic, for any polygon).
    const Vec3d& p0 = t.points[t.corner_vertex[b]];
    Vec3d twice_area(0, 0, 0);
    for (std::uint32_t c = b + 1; c + 1 < e; ++c)
      twice_area += OpenMesh::cross(t.points[t.corner_vertex[c]] - p0,
                                    t.points[t.corner_vertex[c + 1]] - p0);
    face_area[f] = twice_area.norm() / 2;
    for (std::uint32_t c = b; c < e; ++c) {
      corner_face[c] = std::uint32_t(f);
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
  // Components: faces joined through every shared edge (any winding, any number of faces).
  const std::size_t nf = t.face_count();
  std::vector<std::uint32_t> face_parent(nf);
  for (std::uint32_t f = 0; f < nf; ++f) face_parent[f] = f;
  auto find_face = [&](std::uint32_t x) {
    while (face_parent[x] != x) x = face_parent[x] = face_parent[face_parent[x]];
    return x;
  };
  struct Edge {
    std::uint32_t first_side, faces, forward;
  };
  std::vector<Edge> edges;
  for (std::size_t i = 0; i < nc;) {
    std::size_t j = i + 1;
    std::uint32_t forward = sides[i].forward;
    for (; j < nc && sides[j].key == sides[i].key; ++j) {
      forward += sides[j].forward;
      join(sides[i].low, sides[j].low);
      join(sides[i].high, sides[j].high);
      const std::uint32_t a = find_face(corner_face[sides[i].low]);
      const std::uint32_t b = find_face(corner_face[sides[j].low]);
      if (a != b) face_parent[std::max(a, b)] = std::min(a, b);
    }
    edges.push_back({std::uint32_t(i), std::uint32_t(j - i), forward});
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
  info.used_vertices = info.vertices - info.isolated_vertices;

  // Components, numbered in the order of their first faces.
  std::vector<std::uint32_t> face_component(nf);
  std::vector<std::uint32_t> component_of_root(nf, kNoCorner);
  std::vector<long double> area(0);
  for (std::uint32_t f = 0; f < nf; ++f) {
    const std::uint32_t r = find_face(f);
    if (component_of_root[r] == kNoCorner) {
      component_of_root[r] = std::uint32_t(info.components.size());
      info.components.emplace_back().first_face = lm.file_face[f];
      area.push_back(0);
    }
    ComponentInfo& k = info.components[face_component[f] = component_of_root[r]];
    ++k.faces;
    area[face_component[f]] += face_area[f];
  }
  const std::size_t nk = info.components.size();
  std::vector<char> balanced(nk, 1);  // every edge as often forward as backward
  for (const Edge& e : edges) {
    ComponentInfo& k = info.components[face_component[corner_face[sides[e.first_side].low]]];
    ++k.edges;
    if (e.faces == 1) ++k.boundary_edges;
    if (e.faces > 2) ++k.non_manifold_edges;
    if (e.faces == 2 && e.forward != 1) ++k.flipped_edges;
    if (2 * e.forward != e.faces)
      balanced[face_component[corner_face[sides[e.first_side].low]]] = 0;
  }
  // The file vertices each component uses (a bowtie vertex counts in both of its components).
  std::vector<std::uint64_t> uses(nc);
  for (std::uint32_t c = 0; c < nc; ++c)
    uses[c] = (std::uint64_t(face_component[corner_face[c]]) << 32) |
              lm.file_vertex[t.corner_vertex[c]];
  std::sort(uses.begin(), uses.end());
  uses.erase(std::unique(uses.begin(), uses.end()), uses.end());
  std::vector<OpenMesh::VectorT<long double, 3>> centroid(nk, {0, 0, 0});
  for (std::uint64_t u : uses) {
    const std::uint32_t k = std::uint32_t(u >> 32);
    ++info.components[k].vertices;
    const Vec3d& p = t.points[std::uint32_t(u)];
    centroid[k] += OpenMesh::VectorT<long double, 3>(p[0], p[1], p[2]);
  }

  // Boundary loops: two boundary edges meeting at a vertex are in one loop when their
  // corners there are in the same fan (a manifold fan that is open has exactly two boundary
  // edges, its two ends), so a loop passing twice through a vertex (two fans, a bowtie) is
  // two loops. Where a fan has more than two (only through non-manifold edges) all of them
  // are joined into one.
  std::vector<std::uint32_t> loop_parent;
  std::vector<std::uint32_t> loop_component;
  std::vector<std::uint32_t> fan_loop(nc, kNoCorner);  // by the fan's root corner
  auto find_loop = [&](std::uint32_t x) {
    while (loop_parent[x] != x) x = loop_parent[x] = loop_parent[loop_parent[x]];
    return x;
  };
  for (const Edge& e : edges) {
    if (e.faces != 1) continue;
    const Side& s = sides[e.first_side];
    const std::uint32_t id = std::uint32_t(loop_parent.size());
    loop_parent.push_back(id);
    loop_component.push_back(face_component[corner_face[s.low]]);
    for (std::uint32_t corner : {s.low, s.high}) {
      std::uint32_t& owner = fan_loop[find(corner)];
      if (owner == kNoCorner) {
        owner = id;
        continue;
      }
      const std::uint32_t a = find_loop(owner), b = find_loop(id);
      if (a != b) loop_parent[std::max(a, b)] = std::min(a, b);
    }
  }
  for (std::uint32_t l = 0; l < loop_parent.size(); ++l)
    if (find_loop(l) == l) {
      ++info.components[loop_component[l]].boundary_loops;
      ++info.boundary_loops;
    }

  // Volume by the divergence theorem: the sum of the fan triangles' (a . (b x c)) / 6, in
  // coordinates relative to the component's centroid (the result does not depend on the
  // point for a closed, consistently wound component; the centroid keeps it accurate far from
  // the origin).
  std::vector<long double> volume(nk, 0);
  std::vector<Vec3d> origin(nk);
  for (std::size_t k = 0; k < nk; ++k) {
    const auto c = centroid[k] / (long double)info.components[k].vertices;
    origin[k] = Vec3d(double(c[0]), double(c[1]), double(c[2]));
  }
  for (std::uint32_t f = 0; f < nf; ++f) {
    const std::uint32_t k = face_component[f];
    if (!balanced[k]) continue;
    const std::uint32_t b = t.face_start[f], e = t.face_start[f + 1];
    const Vec3d a = t.points[t.corner_vertex[b]] - origin[k];
    for (std::uint32_t c = b + 1; c + 1 < e; ++c)
      volume[k] += OpenMesh::dot(a, OpenMesh::cross(t.points[t.corner_vertex[c]] - origin[k],
                                                    t.points[t.corner_vertex[c + 1]] - origin[k])) /
                   6.0L;
  }
  long double total_area = 0, total_volume = 0;
  bool every_volume = nk > 0;
  long long genus = 0;
  for (std::size_t k = 0; k < nk; ++k) {
    ComponentInfo& c = info.components[k];
    c.area = double(area[k]);
    total_area += area[k];
    if (balanced[k]) {
      c.volume = double(volume[k]);
      total_volume += volume[k];
    } else {
      every_volume = false;
    }
    genus += (2 - c.euler_characteristic()) / 2;
  }
  info.area = double(total_area);
  if (every_volume) info.volume = double(total_volume);
  if (info.closed() && info.non_manifold_edges == 0 && info.non_manifold_vertices == 0 &&
      info.winding_consistent())
    info.genus = genus;
  return info;
}

MeshTopology mesh_topology(const LoadedMesh& lm) {
  MeshTopology out;
  const FaceTable t = face_table(lm.mesh);
  const std::size_t nc = t.corner_vertex.size(), nf = t.face_count();
  std::vector<std::uint32_t> file_corner(nc), corner_face(nc);
  for (std::size_t f = 0; f < nf; ++f)
    for (std::uint32_t c = t.face_start[f]; c < t.face_start[f + 1]; ++c) {
      file_corner[c] = lm.file_vertex[t.corner_vertex[c]];
      corner_face[c] = std::uint32_t(f);
    }
  struct Side {
    std::uint64_t key;
    std::uint32_t low, high;  // this face's corners at the lower and higher vertex
    bool forward;             // the face runs from the lower vertex to the higher
  };
  std::vector<Side> sides(nc);
  for (std::size_t f = 0; f < nf; ++f) {
    const std::uint32_t b = t.face_start[f], e = t.face_start[f + 1];
    for (std::uint32_t c = b; c < e; ++c) {
      const std::uint32_t n = c + 1 == e ? b : c + 1, u = file_corner[c], w = file_corner[n];
      sides[c] = u < w ? Side{(std::uint64_t(u) << 32) | w, c, n, true}
                       : Side{(std::uint64_t(w) << 32) | u, n, c, false};
    }
  }
  std::sort(sides.begin(), sides.end(), [](const Side& a, const Side& b) { return a.key < b.key; });
  std::vector<std::uint32_t> fan(nc), comp(nf);
  for (std::uint32_t c = 0; c < nc; ++c) fan[c] = c;
  for (std::uint32_t f = 0; f < nf; ++f) comp[f] = f;
  auto find = [](std::vector<std::uint32_t>& p, std::uint32_t x) {
    while (p[x] != x) x = p[x] = p[p[x]];
    return x;
  };
  auto join = [&](std::vector<std::uint32_t>& p, std::uint32_t a, std::uint32_t b) {
    a = find(p, a);
    b = find(p, b);
    if (a != b) p[std::max(a, b)] = std::min(a, b);
  };
  std::vector<std::uint32_t> boundary_sides;
  for (std::size_t i = 0; i < nc;) {
    std::size_t j = i + 1;
    for (; j < nc && sides[j].key == sides[i].key; ++j) {
      join(fan, sides[i].low, sides[j].low);
      join(fan, sides[i].high, sides[j].high);
      join(comp, corner_face[sides[i].low], corner_face[sides[j].low]);
    }
    const MeshTopology::Edge edge{std::uint32_t(sides[i].key >> 32), std::uint32_t(sides[i].key)};
    if (j - i == 1) {
      out.boundary_edges.push_back(edge);
      boundary_sides.push_back(std::uint32_t(i));
    }
    if (j - i > 2) out.non_manifold_edges.push_back(edge);
    if (j - i == 2 && sides[i].forward == sides[i + 1].forward) out.flipped_edges.push_back(edge);
    i = j;
  }
  // Non-manifold vertices: corners at one file vertex in more than one fan.
  std::vector<std::uint32_t> first_fan(lm.file_vertex_count, kNoCorner);
  std::vector<char> bad(lm.file_vertex_count, 0);
  for (std::uint32_t c = 0; c < nc; ++c) {
    const std::uint32_t v = file_corner[c], r = find(fan, c);
    if (first_fan[v] == kNoCorner)
      first_fan[v] = r;
    else if (first_fan[v] != r)
      bad[v] = 1;
  }
  for (std::uint32_t v = 0; v < lm.file_vertex_count; ++v)
    if (bad[v]) out.non_manifold_vertices.push_back(v);
  // Boundary loops: boundary edges joined where their corners share a fan (as mesh_info).
  std::vector<std::uint32_t> loop(boundary_sides.size()), fan_loop(nc, kNoCorner);
  for (std::uint32_t l = 0; l < loop.size(); ++l) {
    loop[l] = l;
    const Side& s = sides[boundary_sides[l]];
    for (std::uint32_t corner : {s.low, s.high}) {
      std::uint32_t& owner = fan_loop[find(fan, corner)];
      if (owner == kNoCorner)
        owner = l;
      else
        join(loop, owner, l);
    }
  }
  std::vector<std::uint32_t> loop_number(loop.size(), kNoCorner);
  for (std::uint32_t l = 0; l < loop.size(); ++l) {
    std::uint32_t& n = loop_number[find(loop, l)];
    if (n == kNoCorner) n = std::uint32_t(out.boundary_loops++);
    out.boundary_loop.push_back(n);
  }
  std::vector<std::uint32_t> number(nf, kNoCorner);
  out.face_component.resize(nf);
  for (std::uint32_t f = 0; f < nf; ++f) {
    std::uint32_t& n = number[find(comp, f)];
    if (n == kNoCorner) n = std::uint32_t(out.components++);
    out.face_component[f] = n;
  }
  const std::vector<Vec3d> points(t.points.begin(), t.points.begin() + lm.file_vertex_count);
  const OrientResult o = orient_faces(points, t.face_start, file_corner);
  for (std::uint32_t f = 0; f < nf; ++f)
    if (o.flip[f]) out.flipped_faces.push_back(f);
  return out;
}

FilePlace file_place(const LoadedMesh& m, std::size_t mesh_face, std::size_t mesh_vertex) {
  FilePlace p;
  p.face = m.file_face.empty() ? std::uint32_t(mesh_face) : m.file_face[mesh_face];
  p.vertex = m.file_vertex.empty() ? std::uint32_t(mesh_vertex) : m.file_vertex[mesh_vertex];
  if (p.face < m.face_line.size()) p.face_line = m.face_line[p.face];
  if (p.vertex < m.vertex_line.size()) p.vertex_line = m.vertex_line[p.vertex];
  return p;
}

std::string why_no_lines(const LoadedMesh& m) {
  if (!m.face_line.empty()) return "";
  const std::string& f = m.format;
  if (f == "ply-binary-le" || f == "ply-binary-be") return "binary PLY";
  if (f == "stl") return "binary STL";
  if (f == "om") return "OpenMesh .om, binary";
  if (f == "vtp") return ".vtp, read by VTK";
  if (f == "vtk") return "legacy .vtk, read by VTK";
  if (f == "generated" || f.empty()) return "made in memory";
  return f;
}

}  // namespace meshlit
