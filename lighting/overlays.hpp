#pragma once
// What meshlit draws over the lit surface to inspect it, the same in the app and in
// meshlit-shot, with VTK's stock mappers (never the lit actor's shader, which they do not
// touch), unlit:
//   wireframe       the polygons' own edges (not the triangles they are drawn as)
//   vertex-normals  line glyphs at the vertices, face-normals at the face centroids (length
//                   glyph_scale x the mesh's diagonal, in world space through the inverse
//                   transpose)
//   lights          a marker per light in its frame (a sphere at a point light, a cone along
//                   a spot as wide as its cutoff, a cone towards the mesh for one at infinity)
//   suspects        zero-area faces, and faces whose Newell and cross-product normals are more
//                   than disagreement_degrees apart, in red
//   boundary        edges of one face, a colour per boundary loop (meshio/info.hpp)
//   non-manifold    edges of three faces or more, and vertices of more than one fan
//   flipped         faces whose winding disagrees with their neighbours' (those --orient
//                   would reverse)
//   components      every face in its component's colour
// and, not a flag but a point, the probe's marker: a small 3D cross (arms kMarkerScale x the
// mesh's diagonal) in magenta where the app's pixel probe picked the surface.
// They draw above the surface through VTK's coincident topology resolution (polygon offset,
// the lit surface's own parameters left at zero, so its shader is unchanged). Each layer is
// built when it is first shown and again only when what it shows changes (the mesh, the model
// matrix, the glyph length, the normals, the lights' places), not on every frame.
//
// VTK headers stay out of this header.

#include <memory>
#include <optional>
#include <string>

#include <glm/vec3.hpp>

#include "lighting/scene.hpp"
#include "meshio/diagnostics.hpp"
#include "meshio/mesh.hpp"

class vtkRenderer;

namespace meshlit {

class SceneView;

// The marker's arms, from its centre, as a fraction of the mesh's diagonal; its colour.
inline constexpr double kMarkerScale = 0.02;
inline constexpr double kMarkerRgb[3] = {1.0, 0.0, 1.0};

struct OverlayFlags {
  bool wireframe = false, vertex_normals = false, face_normals = false, lights = false,
       suspect_faces = false;
  double disagreement_degrees = 5;
  bool boundary = false, non_manifold = false, flipped = false, components = false;
  double glyph_scale = 0.03;  // normal glyphs' length, a fraction of the mesh's diagonal
  bool any() const;           // some overlay is asked for
};

// The names --show takes, comma-separated, for both meshlit and meshlit-shot.
inline constexpr const char* kOverlayNames =
    "wireframe, vertex-normals, face-normals, lights, suspects, boundary, non-manifold, "
    "flipped, components";
// Sets the flags the list names ("wireframe,boundary"); "" on success, else one line naming
// the first unknown overlay.
std::string parse_overlay_list(const std::string& list, OverlayFlags& flags);
// "R,G,B", each a finite number in [0, 1]; "" on success, else one line saying why.
std::string parse_background(const std::string& text, Rgb& out);

class Overlays {
 public:
  explicit Overlays(vtkRenderer* renderer);
  ~Overlays();
  Overlays(const Overlays&) = delete;
  Overlays& operator=(const Overlays&) = delete;
  void set_mesh(const LoadedMesh& mesh);  // kept by reference until the next set_mesh; no marker
  // The probe's marker at `point`, in the mesh's own coordinates (so that it stays on the
  // surface when the transform changes), or none; shown from the next update.
  void set_marker(std::optional<glm::dvec3> point);
  std::optional<glm::dvec3> marker() const;
  // Shows what the flags ask for over the scene and camera as they are now, rebuilding only
  // the layers whose input changed.
  void update(const SceneView& view, const OverlayFlags& flags);
  // The Diagnostics panel's selection (meshio/diagnostics.hpp), drawn in magenta over every
  // other layer: its edges as thick lines, its points as large dots, its box where it has
  // one; nullptr shows none. Copied; shown from the next update.
  void set_highlight(const FaultInstance* instance);
  std::size_t suspect_face_count() const;
  // Layers built so far (each build of one layer counts one): for tests.
  int rebuilds() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace meshlit
