#include "meshio/orient.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "meshio/builder.hpp"
#include "meshio/normals.hpp"
#include "meshio/omerr_capture.hpp"

namespace meshlit {

namespace {

struct Side {
  std::uint64_t key;  // (lower file vertex, higher)
  std::uint32_t face;
  bool forward;  // the face runs from the lower vertex to the higher
};

using V3l = OpenMesh::VectorT<long double, 3>;

V3l to_l(const Vec3d& v) { return V3l(v[0], v[1], v[2]); }

}  // namespace

OrientResult orient_faces(const std::vector<Vec3d>& points,
                          const std::vector<std::uint32_t>& face_start,
                          const std::vector<std::uint32_t>& corner_vertex) {
  OrientResult r;
  const std::size_t nf = face_start.empty() ? 0 : face_start.size() - 1;
  r.flip.assign(nf, 0);
  std::vector<Side> sides;
  sides.reserve(corner_vertex.size());
  for (std::uint32_t f = 0; f < nf; ++f)
    for (std::uint32_t c = face_start[f]; c < face_start[f + 1]; ++c) {
      const std::uint32_t n = c + 1 == face_start[f + 1] ? face_start[f] : c + 1;
      const std::uint32_t u = corner_vertex[c], w = corner_vertex[n];
      sides.push_back(u < w ? Side{(std::uint64_t(u) << 32) | w, f, true}
                            : Side{(std::uint64_t(w) << 32) | u, f, false});
    }
  std::sort(sides.begin(), sides.end(), [](const Side& a, const Side& b) {
    return a.key != b.key ? a.key < b.key : a.face < b.face;
  });

  // Manifold edges as links between faces (same = both run the same way: one must flip);
  // faces on any other edge (boundary or non-manifold) cannot belong to a closed component.
  struct Link {
    std::uint32_t to;
    bool same;
  };
  std::vector<std::vector<Link>> links(nf);
  std::vector<char> on_open_edge(nf, 0);
  for (std::size_t i = 0; i < sides.size();) {
    std::size_t j = i + 1;
    while (j < sides.size() && sides[j].key == sides[i].key) ++j;
    if (j - i == 2) {
      const Side &a = sides[i], &b = sides[i + 1];
      links[a.face].push_back({b.face, a.forward == b.forward});
      links[b.face].push_back({a.face, a.forward == b.forward});
    } else {
      for (std::size_t k = i; k < j; ++k) on_open_edge[sides[k].face] = 1;
      if (j - i > 2)
        r.stopping_edges.emplace_back(std::uint32_t(sides[i].key >> 32),
                                      std::uint32_t(sides[i].key));
    }
    i = j;
  }

  // Flood fill, one component at a time, then the component's rule.
  std::vector<char> reached(nf, 0);
  std::vector<std::uint32_t> members, stack;
  for (std::uint32_t seed = 0; seed < nf; ++seed) {
    if (reached[seed]) continue;
    ++r.components;
    members.clear();
    stack.assign(1, seed);
    reached[seed] = 1;
    while (!stack.empty()) {
      const std::uint32_t f = stack.back();
      stack.pop_back();
      members.push_back(f);
      for (const Link& l : links[f]) {
        if (reached[l.to]) continue;
        reached[l.to] = 1;
        r.flip[l.to] = char(r.flip[f] ^ l.same);
        stack.push_back(l.to);
      }
    }
    bool closed = true;
    std::size_t left_flipped = 0;
    for (std::uint32_t f : members) {
      if (on_open_edge[f]) closed = false;
      for (const Link& l : links[f])
        if (f < l.to && (r.flip[f] ^ r.flip[l.to]) != char(l.same)) ++left_flipped;
    }
    r.edges_left_flipped += left_flipped;
    if (left_flipped) closed = false;

    auto face_points = [&](std::uint32_t f, std::uint32_t k) -> const Vec3d& {
      return points[corner_vertex[face_start[f] + k]];
    };
    bool invert = false;
    long double volume = 0;
    if (closed) {
      V3l centroid(0, 0, 0);
      std::size_t corners = 0;
      for (std::uint32_t f : members)
        for (std::uint32_t c = face_start[f]; c < face_start[f + 1]; ++c, ++corners)
          centroid += to_l(points[corner_vertex[c]]);
      centroid /= (long double)corners;
      const Vec3d o{double(centroid[0]), double(centroid[1]), double(centroid[2])};
      for (std::uint32_t f : members) {
        const std::uint32_t n = face_start[f + 1] - face_start[f];
        const Vec3d a = face_points(f, 0) - o;
        long double v = 0;
        for (std::uint32_t k = 1; k + 1 < n; ++k)
          v += OpenMesh::dot(a, OpenMesh::cross(face_points(f, k) - o, face_points(f, k + 1) - o));
        volume += r.flip[f] ? -v : v;
      }
      invert = volume < 0;
    }
    if (!closed || volume == 0) {
      long double kept = 0, flipped = 0;
      for (std::uint32_t f : members) {
        const std::uint32_t n = face_start[f + 1] - face_start[f];
        const Vec3d& p0 = face_points(f, 0);
        Vec3d twice(0, 0, 0);
        for (std::uint32_t k = 1; k + 1 < n; ++k)
          twice += OpenMesh::cross(face_points(f, k) - p0, face_points(f, k + 1) - p0);
        (r.flip[f] ? flipped : kept) += twice.norm();
      }
      invert = flipped > kept;
    }
    std::size_t count = 0;
    for (std::uint32_t f : members) {
      if (invert) r.flip[f] ^= 1;
      count += r.flip[f];
    }
    r.faces_flipped += count;
    if (count) ++r.components_flipped;
  }
  return r;
}

void orient_mesh(LoadedMesh& m) {
  const FaceTable t = face_table(m.mesh);
  const std::size_t nf = t.face_count(), nv = m.file_vertex_count;
  auto file_vertex = [&](std::uint32_t v) { return m.file_vertex.empty() ? v : m.file_vertex[v]; };
  std::vector<std::uint32_t> corners(t.corner_vertex.size());
  for (std::size_t c = 0; c < corners.size(); ++c) corners[c] = file_vertex(t.corner_vertex[c]);
  const std::vector<Vec3d> points(t.points.begin(), t.points.begin() + std::ptrdiff_t(nv));
  const OrientResult o = orient_faces(points, t.face_start, corners);

  LoadReport report = m.report;
  auto note = [&](const std::string& s) {
    if (report.messages.size() < LoadReport::kMaxMessages)
      report.messages.push_back(s);
    else
      ++report.messages_suppressed;
  };
  const int base = m.format == "obj" ? 1 : 0;  // how messages number vertices in the file

  if (o.faces_flipped) {
    // Build again from the file's vertices and the oriented faces, by the loader's rules.
    LoadedMesh out;
    out.format = m.format;
    out.material_library = m.material_library;
    {
      detail::MeshBuilder b(out, m.path);
      detail::OmerrCapture quiet;
      b.reserve(nv, nf);
      for (std::size_t v = 0; v < nv; ++v)
        b.add_vertex(points[v][0], points[v][1], points[v][2], detail::Place{0, v, "vertex"});
      const bool normals = !m.file_corner_normals.empty();
      std::vector<std::uint32_t> idx;
      std::vector<Vec3d> nrm;
      for (std::size_t f = 0; f < nf; ++f) {
        const std::uint32_t s = t.face_start[f], e = t.face_start[f + 1];
        idx.clear();
        nrm.clear();
        for (std::uint32_t k = 0; k < e - s; ++k) {
          // a b c d, flipped: a d c b
          const std::uint32_t c = o.flip[f] && k ? e - k : s + k;
          idx.push_back(corners[c]);
          if (normals) nrm.push_back(m.file_corner_normals[c]);
        }
        b.add_face(idx.data(), idx.size(), detail::Place{0, f}, normals ? nrm.data() : nullptr);
      }
      b.finish();
    }
    // Every face was kept before, so it is kept again, in the same order.
    out.file_face = m.file_face;
    // Indexed by the file's faces and vertices, which the new build keeps: the file's lines stand.
    out.face_line = m.face_line;
    out.vertex_line = m.vertex_line;
    // What loading found stays; the copies are those of the new build, its messages naming
    // the file's face.
    report.messages.erase(
        std::remove_if(report.messages.begin(), report.messages.end(),
                       [](const std::string& s) {
                         return s.find(" would make a complex ") != std::string::npos;
                       }),
        report.messages.end());
    report.faces_split_off = out.report.faces_split_off;
    report.vertices_duplicated = out.report.vertices_duplicated;
    for (const std::string& s : out.report.messages) {
      std::size_t k = 0, end = 5;  // "face K ..."
      while (end < s.size() && s[end] >= '0' && s[end] <= '9') k = k * 10 + (s[end++] - '0');
      note(s.compare(0, 5, "face ") == 0 && end > 5 && k < m.file_face.size()
               ? "face " + std::to_string(m.file_face[k]) + s.substr(end) + " (after --orient)"
               : s);
    }
    out.path = m.path;
    out.report = LoadReport{};
    const std::string path = m.path;
    m = std::move(out);
    m.path = path;
  }
  report.faces_flipped = o.faces_flipped;
  report.components_flipped = o.components_flipped;
  report.orient_stopping_edges = o.stopping_edges.size();
  note("--orient: " + std::to_string(o.faces_flipped) + " faces flipped in " +
       std::to_string(o.components_flipped) + " of " + std::to_string(o.components) +
       " components (closed ones face outward, open ones keep the winding of the larger area)");
  for (const auto& [a, b] : o.stopping_edges)
    note("--orient: the non-manifold edge " + std::to_string(a + base) + "-" +
         std::to_string(b + base) + " (three faces or more) stops the flood fill");
  if (o.edges_left_flipped)
    note("--orient: " + std::to_string(o.edges_left_flipped) +
         " edges stay flipped: a component cannot be wound consistently (non-orientable)");
  m.report = std::move(report);
}

}  // namespace meshlit
