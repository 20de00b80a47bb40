#include "lighting/vtk_scene.hpp"

#include <cmath>

#include <vtkCamera.h>
#include <vtkCell.h>
#include <vtkCellData.h>
#include <vtkCellPicker.h>
#include <vtkDataArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <glm/geometric.hpp>
#include <glm/matrix.hpp>

#include "lighting/camera.hpp"
#include "lighting/face_values_mapper.hpp"
#include "lighting/model.hpp"
#include "meshio/info.hpp"

// probe(): which face and vertex a pixel shows and what the scene's equation gives there, with
// the normal the mode lights with; kept apart from the drawing in vtk_scene.cpp.

namespace meshlit {

std::optional<Probe> probe(SceneView& view, const LoadedMesh& mesh, vtkRenderWindow* window,
                           int x, int y) {
  vtkNew<vtkCellPicker> picker;
  picker->SetTolerance(0);
  picker->PickFromListOn();
  picker->AddPickList(view.actor());
  // At the pixel's centre, where its fragment was shaded.
  if (!picker->Pick(x + 0.5, y + 0.5, 0, view.renderer())) return std::nullopt;
  Probe p;
  picker->GetPickPosition(&p.world.x);
  vtkCamera* cam = view.renderer()->GetActiveCamera();
  glm::dvec3 pos, focal, up;
  cam->GetPosition(&pos.x);
  cam->GetFocalPoint(&focal.x);
  cam->GetViewUp(&up.x);
  const glm::dmat4 v = view_matrix(pos, focal, up), mv = v * view.model();
  p.eye = glm::dvec3(v * glm::dvec4(p.world, 1));
  // The normal the mode lights with: the picked triangle's point normals at the pick's
  // parametric coordinates, or in flat shading its face's normal.
  vtkPolyData* pd = view.const_actor_input();
  vtkCell* cell = pd->GetCell(picker->GetCellId());
  double pc[3];
  picker->GetPCoords(pc);
  const double w[3] = {1 - pc[0] - pc[1], pc[0], pc[1]};
  glm::dvec3 n(0);
  glm::dvec3 a, b, c;
  pd->GetPoint(cell->GetPointId(0), &a.x);
  pd->GetPoint(cell->GetPointId(1), &b.x);
  pd->GetPoint(cell->GetPointId(2), &c.x);
  glm::dvec3 lit = p.eye;  // where the mode evaluates the light, in eye coordinates
  if (vtkDataArray* point_normals = pd->GetPointData()->GetNormals()) {
    for (int k = 0; k < 3 && k < cell->GetNumberOfPoints(); ++k) {
      glm::dvec3 nk;
      point_normals->GetTuple(cell->GetPointId(k), &nk.x);
      n += w[k] * nk;
    }
  } else if (vtkDataArray* face = pd->GetCellData()->GetArray(kFaceValuesArray)) {
    // Flat: the face's normal, and its centroid, the first vertex (every fan triangle's first
    // point) plus the offset the face values hold.
    glm::dvec3 offset;
    for (int k = 0; k < 3; ++k) {
      n[k] = face->GetComponent(picker->GetCellId(), k);
      offset[k] = face->GetComponent(picker->GetCellId(), 4 + k);
    }
    lit = glm::dvec3(mv * glm::dvec4(a + offset, 1));
  }
  const glm::dmat3 nm = normal_matrix(mv);
  p.normal_eye = safe_normalize(nm * n);
  // Facing, as the contract has it: screen winding, swapped when det M < 0. The two cancel for
  // the model-space winding normal taken through the inverse transpose, so that decides.
  const bool front_facing = glm::dot(nm * glm::cross(b - a, c - a), -p.eye) > 0;
  p.model = glm::dvec3(glm::inverse(view.model()) * glm::dvec4(p.world, 1));
  p.mesh_face = view.face_of_triangle(picker->GetCellId());
  if (p.mesh_face < mesh.mesh.n_faces()) {
    // Nearest as seen: in world space, where a non-uniform scale may have changed which it is.
    double best = INFINITY;
    for (const Mesh::VertexHandle v : mesh.mesh.fv_range(Mesh::FaceHandle(int(p.mesh_face)))) {
      const Vec3d& q = mesh.mesh.point(v);
      const double d =
          glm::length(glm::dvec3(view.model() * glm::dvec4(q[0], q[1], q[2], 1)) - p.world);
      if (d < best) {
        best = d;
        p.mesh_vertex = std::size_t(v.idx());
      }
    }
    p.file = file_place(mesh, p.mesh_face, p.mesh_vertex);
  }
  const Scene& s = view.scene();
  p.back = s.two_sided && !front_facing;
  p.shade = shade(lit, p.back ? -p.normal_eye : p.normal_eye, p.back ? view.back() : view.front(),
                  s.global_ambient, eye_lights(s.lights, v, view.model()), s.specular);
  if (unsigned char* px = window->GetPixelData(x, y, x, y, 1)) {
    p.screen = glm::ivec3(px[0], px[1], px[2]);
    delete[] px;
  }
  return p;
}

}  // namespace meshlit
