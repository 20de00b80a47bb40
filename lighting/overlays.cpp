#include "lighting/overlays.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <optional>
#include <utility>
#include <vector>

#include <vtkActor.h>
#include <vtkAppendPolyData.h>
#include <vtkCamera.h>
#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkConeSource.h>
#include <vtkDoubleArray.h>
#include <vtkIdTypeArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkSphereSource.h>
#include <vtkUnsignedCharArray.h>
#include <glm/geometric.hpp>
#include <glm/matrix.hpp>

#include "lighting/face_values_mapper.hpp"
#include "lighting/model.hpp"
#include "lighting/vtk_scene.hpp"
#include "meshio/info.hpp"
#include "meshio/normals.hpp"

namespace meshlit {

namespace {
// Each --show name and the flag it sets: the one list that parsing and any() read.
const std::pair<const char*, bool OverlayFlags::*> kOverlays[] = {
    {"wireframe", &OverlayFlags::wireframe},       {"vertex-normals", &OverlayFlags::vertex_normals},
    {"face-normals", &OverlayFlags::face_normals}, {"lights", &OverlayFlags::lights},
    {"suspects", &OverlayFlags::suspect_faces},    {"boundary", &OverlayFlags::boundary},
    {"non-manifold", &OverlayFlags::non_manifold}, {"flipped", &OverlayFlags::flipped},
    {"components", &OverlayFlags::components}};
}  // namespace

bool OverlayFlags::any() const {
  for (const auto& [name, flag] : kOverlays)
    if (this->*flag) return true;
  return false;
}

std::string parse_overlay_list(const std::string& list, OverlayFlags& f) {
  for (std::size_t b = 0; b <= list.size();) {
    std::size_t e = list.find(',', b);
    if (e == std::string::npos) e = list.size();
    const std::string item = list.substr(b, e - b);
    bool known = false;
    for (const auto& [name, flag] : kOverlays)
      if (item == name) known = f.*flag = true;
    if (!known && !(item.empty() && list.empty()))
      return "--show: unknown overlay '" + item + "' (the overlays: " + kOverlayNames + ")";
    b = e + 1;
  }
  return "";
}

std::string parse_background(const std::string& text, Rgb& out) {
  Rgb c(0);
  const char* p = text.c_str();
  for (int k = 0; k < 3; ++k) {
    char* end = nullptr;
    const double v = std::strtod(p, &end);
    const bool last = k == 2;
    if (end == p || std::isspace((unsigned char)*p) || !std::isfinite(v) || v < 0 || v > 1 ||
        (last ? *end != '\0' : *end != ','))
      return "--background: expected R,G,B with each a number in [0, 1], got '" + text + "'";
    c[k] = v;
    p = end + 1;
  }
  out = c;
  return "";
}

namespace {

// Distinct, saturated colours for loops and components, in turn.
const glm::dvec3 kPalette[] = {{1.0, 0.15, 0.15}, {0.1, 0.8, 0.1},  {0.15, 0.35, 1.0},
                               {1.0, 0.85, 0.0},  {0.8, 0.1, 1.0},  {0.0, 0.9, 0.9},
                               {1.0, 0.5, 0.0},   {0.55, 0.55, 0.55}};
constexpr std::size_t kPaletteSize = sizeof kPalette / sizeof kPalette[0];

using Segs = std::vector<std::pair<glm::dvec3, glm::dvec3>>;

void lines(vtkPolyData* out, const Segs& segs, const std::vector<std::size_t>* colour = nullptr) {
  vtkNew<vtkPoints> pts;
  pts->SetDataTypeToDouble();
  vtkNew<vtkCellArray> cells;
  vtkNew<vtkUnsignedCharArray> rgb;
  rgb->SetNumberOfComponents(3);
  for (std::size_t i = 0; i < segs.size(); ++i) {
    const auto& [a, b] = segs[i];
    const vtkIdType ids[2] = {pts->InsertNextPoint(a.x, a.y, a.z),
                              pts->InsertNextPoint(b.x, b.y, b.z)};
    cells->InsertNextCell(2, ids);
    if (colour) {
      const glm::dvec3 c = kPalette[(*colour)[i] % kPaletteSize] * 255.0;
      rgb->InsertNextTuple3(c.r, c.g, c.b);
    }
  }
  out->Initialize();
  out->SetPoints(pts);
  out->SetLines(cells);
  if (colour) out->GetCellData()->SetScalars(rgb);
}

// Lines between shared points, each point stored once however many edges meet there: for a
// mesh's wireframe a sixth of the points a pair per edge would store and upload (at 1M faces
// 12 MB instead of 72; the frame time did not change measurably, see docs/inspection.md).
void indexed_lines(vtkPolyData* out, const std::vector<glm::dvec3>& points,
                   const std::vector<std::pair<std::uint32_t, std::uint32_t>>& edges) {
  vtkNew<vtkDoubleArray> xyz;
  xyz->SetNumberOfComponents(3);
  xyz->SetNumberOfTuples(vtkIdType(points.size()));
  for (std::size_t i = 0; i < points.size(); ++i) xyz->SetTypedTuple(vtkIdType(i), &points[i].x);
  vtkNew<vtkPoints> pts;
  pts->SetData(xyz);
  vtkNew<vtkIdTypeArray> offsets, connectivity;
  offsets->SetNumberOfValues(vtkIdType(edges.size() + 1));
  connectivity->SetNumberOfValues(vtkIdType(2 * edges.size()));
  for (std::size_t i = 0; i < edges.size(); ++i) {
    offsets->SetValue(vtkIdType(i), vtkIdType(2 * i));
    connectivity->SetValue(vtkIdType(2 * i), edges[i].first);
    connectivity->SetValue(vtkIdType(2 * i + 1), edges[i].second);
  }
  offsets->SetValue(vtkIdType(edges.size()), vtkIdType(2 * edges.size()));
  vtkNew<vtkCellArray> cells;
  cells->SetData(offsets, connectivity);
  out->Initialize();
  out->SetPoints(pts);
  out->SetLines(cells);
}

}  // namespace

struct Overlays::Impl {
  vtkRenderer* renderer;
  const LoadedMesh* mesh = nullptr;
  long mesh_generation = 0;
  FaceTable table;
  std::unique_ptr<MeshTopology> topology;  // computed when a topology layer is first shown
  std::vector<std::size_t> suspects;
  int rebuilds = 0;
  struct Layer {
    vtkNew<vtkPolyData> data;
    vtkNew<vtkPolyDataMapper> mapper;
    vtkNew<vtkActor> actor;
    std::vector<double> key;  // what it was built from; empty: never built
    bool built = false;
  };
  Layer wire, vnormals, fnormals, lights, suspect, boundary, nm_edges, nm_vertices, flipped,
      components, highlight, marker;
  std::optional<FaultInstance> selected;
  // The highlight is drawn by a renderer of its own on the window's next layer, with the
  // same camera and a cleared depth buffer: over the surface even where the surface hides
  // it (a hole seen through the mesh, an edge behind a fold).
  vtkNew<vtkRenderer> top;
  long selection_generation = 0;
  std::optional<glm::dvec3> marker_at;  // model coordinates
  bool table_built = false;

  // Polygons over the surface are drawn 1 unit nearer the eye (glPolygonOffset's factor and
  // units); the lit surface's own offset is zero, so its shader does not change. Lines and
  // points get no slope term from GL (VTK moves their depth in the fragment shader by the
  // units alone), so 2 units left a line hidden by the steep faces around it: the edge of
  // a fin seen obliquely showed 3 of its pixels. 200 units (about 3e-3 of the depth range)
  // show it whole (OverlayImage.nonManifoldEdgeOfAFinSeenObliquely).
  void setup(Layer& l, double r, double g, double b, bool polygons, bool per_cell_colour) {
    l.mapper->SetInputData(l.data);
    if (per_cell_colour) {
      l.mapper->ScalarVisibilityOn();
      l.mapper->SetScalarModeToUseCellData();
      l.mapper->SetColorModeToDirectScalars();
    } else {
      l.mapper->ScalarVisibilityOff();
    }
    if (polygons)
      l.mapper->SetRelativeCoincidentTopologyPolygonOffsetParameters(-1, -1);
    l.mapper->SetRelativeCoincidentTopologyLineOffsetParameters(-2, -200);
    l.mapper->SetRelativeCoincidentTopologyPointOffsetParameter(-200);
    l.actor->SetMapper(l.mapper);
    l.actor->GetProperty()->SetColor(r, g, b);
    l.actor->GetProperty()->LightingOff();
    l.actor->PickableOff();
    l.actor->VisibilityOff();
    renderer->AddActor(l.actor);
  }

  // Rebuilds `l` with `build` when its key changed since the last build.
  template <class Build>
  void refresh(Layer& l, bool shown, const std::vector<double>& key, Build build) {
    l.actor->SetVisibility(shown);
    if (!shown || (l.built && l.key == key)) return;
    build();
    l.key = key;
    l.built = true;
    ++rebuilds;
  }

  const MeshTopology& topo() {
    if (!topology) topology = std::make_unique<MeshTopology>(mesh_topology(*mesh));
    return *topology;
  }
};

Overlays::Overlays(vtkRenderer* renderer) : impl_(std::make_unique<Impl>()) {
  // Polygon offset for coincident topology, with the global offsets at zero: the lit surface
  // keeps its place (and its shader); each overlay is moved towards the eye by its own
  // relative offset.
  vtkMapper::SetResolveCoincidentTopologyToPolygonOffset();
  vtkMapper::SetResolveCoincidentTopologyPolygonOffsetParameters(0, 0);
  vtkMapper::SetResolveCoincidentTopologyLineOffsetParameters(0, 0);
  vtkMapper::SetResolveCoincidentTopologyPointOffsetParameter(0);
  Impl& m = *impl_;
  m.renderer = renderer;
  m.setup(m.wire, 0.05, 0.05, 0.05, false, false);
  m.setup(m.vnormals, 0.2, 0.9, 0.3, false, false);
  m.setup(m.fnormals, 0.9, 0.3, 0.9, false, false);
  m.setup(m.lights, 1.0, 0.9, 0.2, false, false);
  m.setup(m.suspect, 1.0, 0.1, 0.1, true, false);
  m.setup(m.boundary, 1, 1, 1, false, true);
  m.boundary.actor->GetProperty()->SetLineWidth(3);
  m.setup(m.nm_edges, 1.0, 0.45, 0.0, false, false);
  m.nm_edges.actor->GetProperty()->SetLineWidth(3);
  m.setup(m.nm_vertices, 1.0, 0.45, 0.0, false, false);
  m.nm_vertices.actor->GetProperty()->SetPointSize(7);
  m.setup(m.flipped, 0.0, 0.9, 1.0, true, false);
  m.setup(m.components, 1, 1, 1, true, true);
  m.setup(m.marker, kMarkerRgb[0], kMarkerRgb[1], kMarkerRgb[2], false, false);
  m.marker.actor->GetProperty()->SetLineWidth(3);
  m.setup(m.highlight, 1.0, 0.0, 1.0, false, false);
  m.highlight.actor->GetProperty()->SetLineWidth(5);
  m.highlight.actor->GetProperty()->SetPointSize(12);
  m.highlight.mapper->SetRelativeCoincidentTopologyLineOffsetParameters(-4, -400);
  m.highlight.mapper->SetRelativeCoincidentTopologyPointOffsetParameter(-400);
  if (vtkRenderWindow* window = renderer->GetRenderWindow()) {
    renderer->RemoveActor(m.highlight.actor);
    m.top->AddActor(m.highlight.actor);
    m.top->SetLayer(1);
    m.top->PreserveColorBufferOn();
    m.top->PreserveDepthBufferOff();
    m.top->InteractiveOff();
    m.top->SetActiveCamera(renderer->GetActiveCamera());
    if (window->GetNumberOfLayers() < 2) window->SetNumberOfLayers(2);
    window->AddRenderer(m.top);
  }
}

Overlays::~Overlays() {
  for (Impl::Layer* l : {&impl_->wire, &impl_->vnormals, &impl_->fnormals, &impl_->lights,
                         &impl_->suspect, &impl_->boundary, &impl_->nm_edges,
                         &impl_->nm_vertices, &impl_->flipped, &impl_->components,
                         &impl_->highlight, &impl_->marker})
    impl_->renderer->RemoveActor(l->actor);
  impl_->top->RemoveActor(impl_->highlight.actor);
  if (vtkRenderWindow* window = impl_->top->GetRenderWindow()) window->RemoveRenderer(impl_->top);
}

void Overlays::set_mesh(const LoadedMesh& mesh) {
  impl_->mesh = &mesh;
  impl_->table = FaceTable{};  // built when a layer is first shown
  impl_->table_built = false;
  impl_->topology.reset();
  impl_->selected.reset();
  impl_->marker_at.reset();  // it marked a point of the mesh before
  ++impl_->mesh_generation;
}

void Overlays::set_highlight(const FaultInstance* instance) {
  if (instance)
    impl_->selected = *instance;
  else
    impl_->selected.reset();
  ++impl_->selection_generation;
}

void Overlays::set_marker(std::optional<glm::dvec3> point) {
  impl_->marker_at = point;
}

std::optional<glm::dvec3> Overlays::marker() const {
  return impl_->marker_at;
}

std::size_t Overlays::suspect_face_count() const {
  return impl_->suspects.size();
}

int Overlays::rebuilds() const {
  return impl_->rebuilds;
}

void Overlays::update(const SceneView& view, const OverlayFlags& f) {
  Impl& m = *impl_;
  const bool any = f.any() || m.selected || m.marker_at;
  // Nothing shown: no work at all (meshlit-shot without --show builds no table, no bounds).
  const bool have = m.mesh != nullptr && any;
  if (!have) {
    for (Impl::Layer* l : {&m.wire, &m.vnormals, &m.fnormals, &m.lights, &m.suspect,
                           &m.boundary, &m.nm_edges, &m.nm_vertices, &m.flipped, &m.components,
                           &m.highlight, &m.marker})
      l->actor->VisibilityOff();
    return;
  }
  const glm::dmat4 model = view.model();
  const glm::dmat3 nm = normal_matrix(model);
  auto world = [&](const Vec3d& p) { return glm::dvec3(model * glm::dvec4(p[0], p[1], p[2], 1)); };
  if (!m.table_built) {
    m.table = face_table(m.mesh->mesh);
    m.table_built = true;
  }
  const FaceTable& t = m.table;
  // What every layer depends on: the mesh and where the model matrix puts it.
  std::vector<double> base{double(m.mesh_generation)};
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r) base.push_back(model[c][r]);
  auto with = [&](std::initializer_list<double> more) {
    std::vector<double> k = base;
    k.insert(k.end(), more);
    return k;
  };
  glm::dvec3 lo(1e300), hi(-1e300);
  auto bounds = [&] {
    lo = glm::dvec3(1e300), hi = glm::dvec3(-1e300);
    for (const Vec3d& p : t.points) {
      const glm::dvec3 w = world(p);
      lo = glm::min(lo, w);
      hi = glm::max(hi, w);
    }
    return glm::length(hi - lo);
  };
  const double diagonal = bounds();
  const double len = f.glyph_scale * diagonal;
  auto polygons = [&](vtkPolyData* out, const std::vector<std::uint32_t>& faces,
                      const std::vector<std::size_t>* colour) {
    vtkNew<vtkPoints> pts;
    pts->SetDataTypeToDouble();
    vtkNew<vtkCellArray> polys;
    vtkNew<vtkUnsignedCharArray> rgb;
    rgb->SetNumberOfComponents(3);
    for (std::size_t i = 0; i < faces.size(); ++i) {
      const std::uint32_t face = faces[i];
      std::vector<vtkIdType> ids;
      for (std::uint32_t k = t.face_start[face]; k < t.face_start[face + 1]; ++k) {
        const glm::dvec3 w = world(t.points[t.corner_vertex[k]]);
        ids.push_back(pts->InsertNextPoint(w.x, w.y, w.z));
      }
      polys->InsertNextCell(vtkIdType(ids.size()), ids.data());
      if (colour) {
        const glm::dvec3 c = kPalette[(*colour)[i] % kPaletteSize] * 255.0;
        rgb->InsertNextTuple3(c.r, c.g, c.b);
      }
    }
    out->Initialize();
    out->SetPoints(pts);
    out->SetPolys(polys);
    if (colour) out->GetCellData()->SetScalars(rgb);
  };
  auto file_point = [&](std::uint32_t v) { return world(t.points[v]); };

  m.refresh(m.wire, f.wireframe, base, [&] {
    // The polygons' own edges, each once (not the fans they are drawn as).
    std::vector<std::pair<std::uint32_t, std::uint32_t>> edges;
    for (std::size_t face = 0; face < t.face_count(); ++face) {
      const std::uint32_t b = t.face_start[face], e = t.face_start[face + 1];
      for (std::uint32_t k = b; k < e; ++k) {
        const std::uint32_t u = t.corner_vertex[k], w = t.corner_vertex[k + 1 == e ? b : k + 1];
        edges.push_back({std::min(u, w), std::max(u, w)});
      }
    }
    std::sort(edges.begin(), edges.end());
    edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
    std::vector<glm::dvec3> points(t.points.size());
    for (std::size_t v = 0; v < points.size(); ++v) points[v] = file_point(std::uint32_t(v));
    indexed_lines(m.wire.data, points, edges);
  });

  auto* lit = view.const_actor_input();
  m.refresh(m.vnormals, f.vertex_normals, with({len, double(lit->GetMTime())}), [&] {
    Segs segs;
    vtkDataArray* n = lit->GetPointData()->GetNormals();
    for (vtkIdType i = 0; n && i < lit->GetNumberOfPoints(); ++i) {
      glm::dvec3 p, nn;
      lit->GetPoint(i, &p.x);
      n->GetTuple(i, &nn.x);
      const glm::dvec3 pw = glm::dvec3(model * glm::dvec4(p, 1));
      segs.push_back({pw, pw + len * safe_normalize(nm * nn)});
    }
    // Flat shading's vertices carry no normal: each corner of a face is lit with the face's,
    // which its first triangle's entry holds (a polygon's triangles follow each other).
    vtkDataArray* face = n ? nullptr : lit->GetCellData()->GetArray(kFaceValuesArray);
    vtkIdType triangle = 0;
    for (std::size_t fi = 0; face && fi < t.face_count(); ++fi) {
      const std::uint32_t b = t.face_start[fi], e = t.face_start[fi + 1];
      glm::dvec3 nn;
      for (int k = 0; k < 3; ++k) nn[k] = face->GetComponent(triangle, k);
      triangle += vtkIdType(e - b - 2);
      for (std::uint32_t k = b; k < e; ++k) {
        const glm::dvec3 pw = world(t.points[t.corner_vertex[k]]);
        segs.push_back({pw, pw + len * safe_normalize(nm * nn)});
      }
    }
    lines(m.vnormals.data, segs);
  });

  const bool use_cross = view.scene().normals.face == FaceNormalSource::cross;
  const std::vector<double> normals_key = with({len, f.disagreement_degrees, double(use_cross)});
  auto face_normals_and_suspects = [&] {
    std::vector<Vec3d> newell, cross;
    compute_face_normals<double>(t, FaceNormalMethod::newell, newell);
    compute_face_normals<double>(t, FaceNormalMethod::cross, cross);
    Segs segs;
    m.suspects.clear();
    for (std::size_t face = 0; face < t.face_count(); ++face) {
      glm::dvec3 c(0);
      const std::uint32_t b = t.face_start[face], e = t.face_start[face + 1];
      for (std::uint32_t k = b; k < e; ++k) c += world(t.points[t.corner_vertex[k]]);
      c /= double(e - b);
      const Vec3d& fnv = use_cross ? cross[face] : newell[face];
      segs.push_back({c, c + len * safe_normalize(nm * glm::dvec3(fnv[0], fnv[1], fnv[2]))});
      const bool degenerate = newell[face].sqrnorm() == 0;
      if (degenerate ||
          angle_between(newell[face], cross[face]) * 180 / M_PI > f.disagreement_degrees)
        m.suspects.push_back(face);
    }
    return segs;
  };
  m.refresh(m.fnormals, f.face_normals, normals_key,
            [&] { lines(m.fnormals.data, face_normals_and_suspects()); });
  m.refresh(m.suspect, f.suspect_faces, normals_key, [&] {
    face_normals_and_suspects();
    std::vector<std::uint32_t> faces(m.suspects.begin(), m.suspects.end());
    polygons(m.suspect.data, faces, nullptr);
  });

  m.refresh(m.boundary, f.boundary, base, [&] {
    const MeshTopology& topo = m.topo();
    Segs segs;
    std::vector<std::size_t> colour;
    for (std::size_t i = 0; i < topo.boundary_edges.size(); ++i) {
      segs.push_back({file_point(topo.boundary_edges[i].first),
                      file_point(topo.boundary_edges[i].second)});
      colour.push_back(topo.boundary_loop[i]);
    }
    lines(m.boundary.data, segs, &colour);
  });
  m.refresh(m.nm_edges, f.non_manifold, base, [&] {
    Segs segs;
    for (const auto& [u, w] : m.topo().non_manifold_edges)
      segs.push_back({file_point(u), file_point(w)});
    lines(m.nm_edges.data, segs);
  });
  m.refresh(m.nm_vertices, f.non_manifold, base, [&] {
    vtkNew<vtkPoints> pts;
    pts->SetDataTypeToDouble();
    vtkNew<vtkCellArray> verts;
    for (std::uint32_t v : m.topo().non_manifold_vertices) {
      const glm::dvec3 p = file_point(v);
      const vtkIdType id = pts->InsertNextPoint(p.x, p.y, p.z);
      verts->InsertNextCell(1, &id);
    }
    m.nm_vertices.data->Initialize();
    m.nm_vertices.data->SetPoints(pts);
    m.nm_vertices.data->SetVerts(verts);
  });
  m.refresh(m.flipped, f.flipped, base,
            [&] { polygons(m.flipped.data, m.topo().flipped_faces, nullptr); });
  m.refresh(m.components, f.components, base, [&] {
    std::vector<std::uint32_t> faces(t.face_count());
    std::vector<std::size_t> colour(t.face_count());
    for (std::uint32_t face = 0; face < faces.size(); ++face) {
      faces[face] = face;
      colour[face] = m.topo().face_component[face];
    }
    polygons(m.components.data, faces, &colour);
  });

  m.refresh(m.highlight, m.selected.has_value(), with({double(m.selection_generation)}), [&] {
    const FaultInstance& sel = *m.selected;
    Segs segs;
    for (const auto& [u, w] : sel.edges) segs.push_back({file_point(u), file_point(w)});
    if (sel.box) {
      const Vec3d c[2] = {sel.lo, sel.hi};
      auto corner = [&](int i) { return world(Vec3d(c[i & 1][0], c[(i >> 1) & 1][1], c[i >> 2][2])); };
      for (int i = 0; i < 8; ++i)
        for (int bit : {1, 2, 4})
          if (!(i & bit)) segs.push_back({corner(i), corner(i | bit)});
    }
    lines(m.highlight.data, segs);
    if (!sel.points.empty()) {
      vtkNew<vtkCellArray> verts;
      vtkPoints* pts = m.highlight.data->GetPoints();
      for (std::uint32_t v : sel.points) {
        const glm::dvec3 p = file_point(v);
        const vtkIdType id = pts->InsertNextPoint(p.x, p.y, p.z);
        verts->InsertNextCell(1, &id);
      }
      m.highlight.data->SetVerts(verts);
    }
  });

  const glm::dvec3 mark = m.marker_at.value_or(glm::dvec3(0));
  m.refresh(m.marker, m.marker_at.has_value(), with({diagonal, mark.x, mark.y, mark.z}), [&] {
    // Arms along the world axes: whichever way the surface faces, some lie along it (drawn
    // above it by the line offset) or stand out of it.
    const glm::dvec3 c = glm::dvec3(model * glm::dvec4(mark, 1));
    const double arm = kMarkerScale * diagonal;
    Segs segs;
    for (int axis = 0; axis < 3; ++axis) {
      glm::dvec3 d(0);
      d[axis] = arm;
      segs.push_back({c - d, c + d});
    }
    lines(m.marker.data, segs);
  });

  // Lights in world coordinates for the camera as it is now (camera lights follow it): the key
  // is where the markers go, so moving the camera rebuilds them only when a light moves.
  vtkCamera* cam = m.renderer->GetActiveCamera();
  glm::dvec3 pos, focal, up;
  cam->GetPosition(&pos.x);
  cam->GetFocalPoint(&focal.x);
  cam->GetViewUp(&up.x);
  const glm::dmat4 v = view_matrix(pos, focal, up), inv = glm::inverse(v);
  const glm::dvec3 centre = 0.5 * (lo + hi);
  std::vector<EyeLight> eye;
  std::vector<double> light_key = with({diagonal});
  if (f.lights) {
    eye = eye_lights(view.scene().lights, v, model);
    for (const EyeLight& l : eye) {
      const glm::dvec3 p = glm::dvec3(inv * glm::dvec4(l.position, 1));
      const glm::dvec3 d = glm::dmat3(inv) * l.direction, s = glm::dmat3(inv) * l.spot_direction;
      light_key.insert(light_key.end(), {double(l.at_infinity), double(l.spot), p.x, p.y, p.z, d.x,
                                         d.y, d.z, s.x, s.y, s.z, l.spot_cos_cutoff});
    }
  }
  m.refresh(m.lights, f.lights, light_key, [&] {
    vtkNew<vtkAppendPolyData> all;
    for (const EyeLight& l : eye) {
      if (l.at_infinity) {
        const glm::dvec3 d = safe_normalize(glm::dmat3(inv) * l.direction);
        vtkNew<vtkConeSource> arrow;  // a thin cone pointing from the light's side to the mesh
        arrow->SetCenter(&(centre + d * (0.75 * diagonal))[0]);
        arrow->SetDirection(-d.x, -d.y, -d.z);
        arrow->SetHeight(0.08 * diagonal);
        arrow->SetRadius(0.015 * diagonal);
        arrow->Update();
        all->AddInputData(arrow->GetOutput());
        continue;
      }
      const glm::dvec3 p = glm::dvec3(inv * glm::dvec4(l.position, 1));
      if (l.spot) {
        const glm::dvec3 d = safe_normalize(glm::dmat3(inv) * l.spot_direction);
        const double angle = std::acos(std::min(1.0, std::max(0.0, l.spot_cos_cutoff)));
        const double h = 0.1 * diagonal;
        vtkNew<vtkConeSource> cone;  // opening as wide as the cutoff, its apex at the light
        cone->SetHeight(h);
        cone->SetRadius(std::min(h * std::tan(angle), 2 * h));
        cone->SetResolution(24);
        cone->SetDirection(-d.x, -d.y, -d.z);
        cone->SetCenter(&(p + d * (h / 2))[0]);
        cone->Update();
        all->AddInputData(cone->GetOutput());
      } else {
        vtkNew<vtkSphereSource> s;
        s->SetCenter(p.x, p.y, p.z);
        s->SetRadius(0.015 * diagonal);
        s->Update();
        all->AddInputData(s->GetOutput());
      }
    }
    if (all->GetNumberOfInputConnections(0) > 0) {
      all->Update();
      m.lights.data->ShallowCopy(all->GetOutput());
    } else {
      m.lights.data->Initialize();
    }
  });
  // Markers and glyphs reach beyond the mesh: the depth range takes them in, unless the scene
  // gives its own.
  if (f.lights || f.vertex_normals || f.face_normals) {
    if (const auto& range = view.scene().camera.clipping_range)
      apply_clipping_range(m.renderer, (*range)[0], (*range)[1]);
    else
      m.renderer->ResetCameraClippingRange();
  }
}

}  // namespace meshlit
