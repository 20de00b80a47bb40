#pragma once
// What the app draws over the lit surface to inspect it, with VTK's stock mappers (never the
// lit actor's shader, which they do not touch): the wireframe, face and vertex normals as
// line glyphs (length 3 % of the mesh's diagonal, in world space through the inverse
// transpose), a marker for each light in its frame (a sphere at a point light, a cone along a
// spot, a line towards a light at infinity), and the faces worth a look in red: zero area, or
// Newell and the cross product more than `disagreement_degrees` apart.

#include <memory>

#include "meshio/mesh.hpp"

class vtkRenderer;

namespace meshlit {

class SceneView;

struct OverlayFlags {
  bool wireframe = false, vertex_normals = false, face_normals = false, lights = false,
       suspect_faces = false;
  double disagreement_degrees = 5;
};

class Overlays {
 public:
  explicit Overlays(vtkRenderer* renderer);
  ~Overlays();
  void set_mesh(const LoadedMesh& mesh);
  // Rebuilds what the flags show for the scene and camera as they are now.
  void update(const SceneView& view, const OverlayFlags& flags);
  std::size_t suspect_face_count() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace meshlit
