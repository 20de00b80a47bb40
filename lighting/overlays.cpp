#include "app/overlays.hpp"

#include <cmath>

#include <vtkActor.h>
#include <vtkAppendPolyData.h>
#include <vtkCamera.h>
#include <vtkCellArray.h>
#include <vtkConeSource.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkRenderer.h>
#include <vtkSphereSource.h>
#include <glm/geometric.hpp>
#include <glm/matrix.hpp>

#include "lighting/model.hpp"
#include "lighting/vtk_scene.hpp"
#include "meshio/normals.hpp"

namespace meshlit {

struct Overlays::Impl {
  vtkRenderer* renderer;
  const LoadedMesh* mesh = nullptr;
  FaceTable table;
  std::vector<std::size_t> suspects;
  struct Layer {
    vtkNew<vtkPolyData> data;
    vtkNew<vtkPolyDataMapper> mapper;
    vtkNew<vtkActor> actor;
  };
  Layer wire, vnormals, fnormals, lights, suspect;
  double diagonal = 1;

  void setup(Layer& l, double r, double g, double b, bool lines) {
    l.mapper->SetInputData(l.data);
    l.mapper->ScalarVisibilityOff();
    l.mapper->SetResolveCoincidentTopologyToPolygonOffset();
    l.actor->SetMapper(l.mapper);
    l.actor->GetProperty()->SetColor(r, g, b);
    l.actor->GetProperty()->LightingOff();
    if (lines) l.actor->GetProperty()->SetLineWidth(1);
    l.actor->PickableOff();
    l.actor->VisibilityOff();
    renderer->AddActor(l.actor);
  }
};

Overlays::Overlays(vtkRenderer* renderer) : impl_(std::make_unique<Impl>()) {
  impl_->renderer = renderer;
  impl_->setup(impl_->wire, 0.05, 0.05, 0.05, true);
  impl_->wire.actor->GetProperty()->SetRepresentationToWireframe();
  impl_->setup(impl_->vnormals, 0.2, 0.9, 0.3, true);
  impl_->setup(impl_->fnormals, 0.9, 0.3, 0.9, true);
  impl_->setup(impl_->lights, 1.0, 0.9, 0.2, false);
  impl_->setup(impl_->suspect, 1.0, 0.1, 0.1, false);
}

Overlays::~Overlays() = default;

void Overlays::set_mesh(const LoadedMesh& mesh) {
  impl_->mesh = &mesh;
  impl_->table = face_table(mesh.mesh);
}

std::size_t Overlays::suspect_face_count() const {
  return impl_->suspects.size();
}

namespace {

void lines(vtkPolyData* out, const std::vector<std::pair<glm::dvec3, glm::dvec3>>& segs) {
  vtkNew<vtkPoints> pts;
  vtkNew<vtkCellArray> cells;
  for (const auto& [a, b] : segs) {
    const vtkIdType ids[2] = {pts->InsertNextPoint(a.x, a.y, a.z),
                              pts->InsertNextPoint(b.x, b.y, b.z)};
    cells->InsertNextCell(2, ids);
  }
  out->Initialize();
  out->SetPoints(pts);
  out->SetLines(cells);
}

}  // namespace

void Overlays::update(const SceneView& view, const OverlayFlags& f) {
  Impl& m = *impl_;
  const bool have = m.mesh != nullptr;
  m.wire.actor->SetVisibility(have && f.wireframe);
  m.vnormals.actor->SetVisibility(have && f.vertex_normals);
  m.fnormals.actor->SetVisibility(have && f.face_normals);
  m.lights.actor->SetVisibility(have && f.lights);
  m.suspect.actor->SetVisibility(have && f.suspect_faces);
  if (!have) return;
  const glm::dmat4 model = view.model();
  const glm::dmat3 nm = normal_matrix(model);
  auto world = [&](const Vec3d& p) { return glm::dvec3(model * glm::dvec4(p[0], p[1], p[2], 1)); };
  const FaceTable& t = m.table;
  glm::dvec3 lo(1e300), hi(-1e300);
  for (const Vec3d& p : t.points) {
    const glm::dvec3 w = world(p);
    lo = glm::min(lo, w);
    hi = glm::max(hi, w);
  }
  m.diagonal = glm::length(hi - lo);
  const double len = 0.03 * m.diagonal;
  auto* lit = view.const_actor_input();
  if (f.wireframe) {  // the polygons' own edges, not the fans they are drawn as
    vtkNew<vtkPoints> pts;
    pts->SetDataTypeToDouble();
    for (const Vec3d& p : t.points) {
      const glm::dvec3 w = world(p);
      pts->InsertNextPoint(w.x, w.y, w.z);
    }
    vtkNew<vtkCellArray> polys;
    for (std::size_t face = 0; face < t.face_count(); ++face) {
      std::vector<vtkIdType> ids(t.corner_vertex.begin() + t.face_start[face],
                                 t.corner_vertex.begin() + t.face_start[face + 1]);
      polys->InsertNextCell(vtkIdType(ids.size()), ids.data());
    }
    m.wire.data->Initialize();
    m.wire.data->SetPoints(pts);
    m.wire.data->SetPolys(polys);
  }
  if (f.vertex_normals) {
    std::vector<std::pair<glm::dvec3, glm::dvec3>> segs;
    vtkDataArray* n = lit->GetPointData()->GetNormals();
    for (vtkIdType i = 0; i < lit->GetNumberOfPoints(); ++i) {
      glm::dvec3 p, nn;
      lit->GetPoint(i, &p.x);
      n->GetTuple(i, &nn.x);
      const glm::dvec3 pw = glm::dvec3(model * glm::dvec4(p, 1));
      segs.push_back({pw, pw + len * safe_normalize(nm * nn)});
    }
    lines(m.vnormals.data, segs);
  }
  if (f.face_normals || f.suspect_faces) {
    std::vector<Vec3d> newell, cross;
    compute_face_normals<double>(t, FaceNormalMethod::newell, newell);
    compute_face_normals<double>(t, FaceNormalMethod::cross, cross);
    const bool use_cross = view.scene().normals.face == FaceNormalSource::cross;
    std::vector<std::pair<glm::dvec3, glm::dvec3>> segs;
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
    lines(m.fnormals.data, segs);
    vtkNew<vtkPoints> pts;
    vtkNew<vtkCellArray> polys;
    for (std::size_t face : m.suspects) {
      const std::uint32_t b = t.face_start[face], e = t.face_start[face + 1];
      std::vector<vtkIdType> ids;
      for (std::uint32_t k = b; k < e; ++k) {
        const glm::dvec3 w = world(t.points[t.corner_vertex[k]]);
        ids.push_back(pts->InsertNextPoint(w.x, w.y, w.z));
      }
      polys->InsertNextCell(vtkIdType(ids.size()), ids.data());
    }
    m.suspect.data->Initialize();
    m.suspect.data->SetPoints(pts);
    m.suspect.data->SetPolys(polys);
  }
  if (f.lights) {
    // Lights in world coordinates for the camera as it is now (camera lights follow it).
    vtkCamera* cam = m.renderer->GetActiveCamera();
    glm::dvec3 pos, focal, up;
    cam->GetPosition(&pos.x);
    cam->GetFocalPoint(&focal.x);
    cam->GetViewUp(&up.x);
    const glm::dmat4 v = view_matrix(pos, focal, up), inv = glm::inverse(v);
    const glm::dvec3 centre = 0.5 * (lo + hi);
    vtkNew<vtkAppendPolyData> all;
    for (const EyeLight& l : eye_lights(view.scene().lights, v, model)) {
      if (l.at_infinity) {
        const glm::dvec3 d = safe_normalize(glm::dmat3(inv) * l.direction);
        vtkNew<vtkConeSource> arrow;  // a thin cone pointing from the light's side to the mesh
        arrow->SetCenter(&(centre + d * (0.75 * m.diagonal))[0]);
        arrow->SetDirection(-d.x, -d.y, -d.z);
        arrow->SetHeight(0.08 * m.diagonal);
        arrow->SetRadius(0.015 * m.diagonal);
        arrow->Update();
        all->AddInputData(arrow->GetOutput());
        continue;
      }
      const glm::dvec3 p = glm::dvec3(inv * glm::dvec4(l.position, 1));
      if (l.spot) {
        const glm::dvec3 d = safe_normalize(glm::dmat3(inv) * l.spot_direction);
        const double angle = std::acos(std::min(1.0, std::max(0.0, l.spot_cos_cutoff)));
        const double h = 0.1 * m.diagonal;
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
        s->SetRadius(0.015 * m.diagonal);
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
  }
}

}  // namespace meshlit
