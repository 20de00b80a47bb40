#include "meshio/diagnostics.hpp"

#include <cmath>

#include "meshio/info.hpp"
#include "meshio/normals.hpp"

namespace meshlit {
namespace {

using Edge = std::pair<std::uint32_t, std::uint32_t>;

struct Builder {
  const FaceTable& t;
  const LoadedMesh& m;

  const Vec3d& point(std::uint32_t file_vertex) const { return t.points[file_vertex]; }
  void grow(FaultInstance& i, const Vec3d& p, bool first) const {
    if (first) {
      i.lo = i.hi = p;
    } else {
      i.lo.minimize(p);
      i.hi.maximize(p);
    }
  }
  FaultInstance edge(const Edge& e, const std::string& label) const {
    FaultInstance i;
    i.label = label;
    i.edges.push_back(e);
    grow(i, point(e.first), true);
    grow(i, point(e.second), false);
    return i;
  }
  FaultInstance vertex(std::uint32_t v) const {
    FaultInstance i;
    i.label = "vertex " + std::to_string(v);
    i.points.push_back(v);
    grow(i, point(v), true);
    return i;
  }
  // A mesh face by its file index, its outline drawn.
  FaultInstance face(std::size_t f, const std::string& detail = "") const {
    FaultInstance i;
    i.label = "face " + std::to_string(m.file_face[f]) + detail;
    const std::uint32_t b = t.face_start[f], e = t.face_start[f + 1];
    for (std::uint32_t c = b; c < e; ++c) {
      const std::uint32_t n = c + 1 == e ? b : c + 1;
      const std::uint32_t u = m.file_vertex[t.corner_vertex[c]],
                          w = m.file_vertex[t.corner_vertex[n]];
      i.edges.push_back({u, w});
      grow(i, point(u), c == b);
    }
    return i;
  }
};

void add(Diagnostic& d, FaultInstance&& i) {
  if (d.instances.size() < Diagnostic::kMaxInstances) d.instances.push_back(std::move(i));
}

std::string edge_name(const Edge& e) {
  return "edge " + std::to_string(e.first) + "-" + std::to_string(e.second);
}

}  // namespace

const std::vector<std::string>& diagnostic_kinds() {
  static const std::vector<std::string> kinds = {
      "boundary loops",   "non-manifold edges", "non-manifold vertices",
      "flipped edges",    "degenerate faces",   "Newell/cross over 1 degree",
      "isolated vertices", "faces on copied vertices", "components"};
  return kinds;
}

std::vector<Diagnostic> diagnose(const LoadedMesh& m) {
  const MeshInfo info = mesh_info(m);
  const MeshTopology topo = mesh_topology(m);
  const FaceTable t = face_table(m.mesh);
  const Builder b{t, m};
  std::vector<Diagnostic> out(9);

  Diagnostic& loops = out[0];
  loops = {diagnostic_kinds()[0], info.boundary_loops,
           "open borders and holes: edges of one face, chained into loops", {}};
  {
    std::vector<std::vector<Edge>> by_loop(topo.boundary_loops);
    for (std::size_t e = 0; e < topo.boundary_edges.size(); ++e)
      by_loop[topo.boundary_loop[e]].push_back(topo.boundary_edges[e]);
    for (std::size_t l = 0; l < by_loop.size(); ++l) {
      FaultInstance i;
      i.label = "loop " + std::to_string(l) + " (" + std::to_string(by_loop[l].size()) +
                (by_loop[l].size() == 1 ? " edge)" : " edges)");
      for (std::size_t k = 0; k < by_loop[l].size(); ++k) {
        b.grow(i, b.point(by_loop[l][k].first), k == 0);
        b.grow(i, b.point(by_loop[l][k].second), false);
      }
      i.edges = std::move(by_loop[l]);
      add(loops, std::move(i));
    }
  }

  out[1] = {diagnostic_kinds()[1], info.non_manifold_edges,
            "edges of three faces or more: no inside and outside along them", {}};
  for (const Edge& e : topo.non_manifold_edges) add(out[1], b.edge(e, edge_name(e)));

  out[2] = {diagnostic_kinds()[2], info.non_manifold_vertices,
            "vertices where fans of faces meet at a point only (a bowtie)", {}};
  for (std::uint32_t v : topo.non_manifold_vertices) add(out[2], b.vertex(v));

  out[3] = {diagnostic_kinds()[3], info.flipped_edges,
            "edges whose two faces run the same way: inconsistent winding (--orient fixes it)",
            {}};
  for (const Edge& e : topo.flipped_edges) add(out[3], b.edge(e, edge_name(e)));

  out[4] = {diagnostic_kinds()[4], info.degenerate_faces,
            "faces of zero area: no normal of their own", {}};
  out[5] = {diagnostic_kinds()[5], info.faces_over_1_degree,
            "non-planar or badly shaped faces: the two face normals disagree", {}};
  std::vector<Vec3d> poly;
  for (std::size_t f = 0; f < t.face_count(); ++f) {
    poly.clear();
    for (std::uint32_t c = t.face_start[f]; c < t.face_start[f + 1]; ++c)
      poly.push_back(t.points[t.corner_vertex[c]]);
    const Vec3d nn = unit_or_zero(newell_normal(poly.data(), poly.size()));
    if (nn.sqrnorm() == 0) {
      add(out[4], b.face(f));
      continue;
    }
    const Vec3d nc = unit_or_zero(cross_normal(poly.data(), poly.size()));
    const double deg = nc.sqrnorm() == 0 ? 180.0 : angle_between(nn, nc) * 180 / M_PI;
    if (deg > 1) {
      char detail[48];
      std::snprintf(detail, sizeof detail, " (%.3g degrees)", deg);
      add(out[5], b.face(f, detail));
    }
  }

  out[6] = {diagnostic_kinds()[6], info.isolated_vertices, "vertices no face uses", {}};
  {
    std::vector<char> used(m.file_vertex_count, 0);
    for (std::uint32_t v : t.corner_vertex) used[m.file_vertex[v]] = 1;
    for (std::uint32_t v = 0; v < m.file_vertex_count; ++v)
      if (!used[v]) add(out[6], b.vertex(v));
  }

  out[7] = {diagnostic_kinds()[7], m.report.faces_split_off,
            "faces the mesh structure refused, kept on copies of their vertices", {}};
  for (std::size_t f = 0; f < t.face_count(); ++f)
    for (std::uint32_t c = t.face_start[f]; c < t.face_start[f + 1]; ++c)
      if (t.corner_vertex[c] >= m.file_vertex_count) {
        add(out[7], b.face(f));
        break;
      }

  out[8] = {diagnostic_kinds()[8], info.components.size(),
            "pieces of the mesh: faces joined through shared edges", {}};
  {
    std::vector<FaultInstance> comps(topo.components);
    std::vector<char> seen(topo.components, 0);
    for (std::size_t f = 0; f < t.face_count(); ++f) {
      FaultInstance& i = comps[topo.face_component[f]];
      for (std::uint32_t c = t.face_start[f]; c < t.face_start[f + 1]; ++c) {
        b.grow(i, t.points[t.corner_vertex[c]], !seen[topo.face_component[f]]);
        seen[topo.face_component[f]] = 1;
      }
    }
    for (std::size_t k = 0; k < comps.size(); ++k) {
      const ComponentInfo& c = info.components[k];
      comps[k].label = "component " + std::to_string(k) + " (" + std::to_string(c.faces) +
                       (c.faces == 1 ? " face" : " faces") + ", first face " +
                       std::to_string(c.first_face) + ")";
      comps[k].box = true;
      add(out[8], std::move(comps[k]));
    }
  }
  return out;
}

}  // namespace meshlit
