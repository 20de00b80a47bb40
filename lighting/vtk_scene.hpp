#pragma once
// The thin VTK adapter: one renderer with the scene's mesh drawn by VTK's OpenGL2 polydata
// mapper, whose lighting is replaced completely by the shaders of shader.hpp. None of the model
// comes from VTK's lights or vtkProperty: VTK keeps one headlight only so that its templates
// compute eye-space positions and normals, and the property is never changed after set-up
// (any vtkProperty change would rebuild the shader). Lights and materials live in uniforms,
// set for each render on vtkCommand::UpdateShaderEvent.
//
// VTK headers stay out of this header: the window and renderer are forward-declared.

#include <memory>
#include <string>
#include <vector>

#include <optional>

#include <glm/vec3.hpp>

#include "lighting/model.hpp"
#include "lighting/scene.hpp"
#include "lighting/shader.hpp"
#include "meshio/info.hpp"
#include "meshio/mesh.hpp"

class vtkRenderer;
class vtkRenderWindow;
class vtkActor;
class vtkPolyData;
class vtkMatrix4x4;
class vtkImageData;

namespace meshlit {

struct ViewStats {
  int program_builds = 0;  // distinct shader programs VTK built for the actor so far
  double normals_ms = 0;   // the last set_mesh's normals
  double shader_ms = 0;    // time of the first render after a structural change
  // A program drawn since the last set_mesh or structural set_scene did not compile or link,
  // and nothing was drawn with it (VTK has printed the GL's log). A bug in meshlit's GLSL, or
  // a GL that refuses it.
  bool program_failed = false;
};

enum class FlatLighting {
  automatic,
  per_triangle,  // once per triangle, in a geometry stage
  per_fragment,  // in the fragment shader, by gl_PrimitiveID
};

class SceneView {
 public:
  SceneView();
  ~SceneView();
  SceneView(const SceneView&) = delete;
  SceneView& operator=(const SceneView&) = delete;

  vtkRenderer* renderer();

  // The mesh with the normals the shading needs (flat: face normals only; Gouraud and Phong:
  // vertex normals). Throws InputError (naming the mesh) for "file" normals it does not have.
  void set_mesh(const LoadedMesh& mesh, const Scene& scene);

  // Everything else: camera, transform, lights, materials, background. Rebuilds the shader
  // only when the plan (its structure) changes; otherwise only uniform values change.
  void set_scene(const Scene& scene, const Material& front, const Material& back, bool specialize);

  // Lighting in the application instead (the course notes' "lighting in the application"):
  // Gouraud colours computed by the CPU reference at every vertex, handed to VTK as vertex
  // colours drawn unlit. Takes effect at the next set_scene; one-sided only (the vertex
  // colours cannot depend on which way a triangle faces).
  void set_cpu_lighting(bool on);
  // Where flat shading evaluates each face's colour (the same colours either way, to the bit):
  // automatic picks the faster for the mesh and image size (shader.hpp, flat_lit_per_fragment).
  // Takes effect at the next set_scene.
  void set_flat_lighting(FlatLighting where);
  // Whether the polydata VTK draws carries vertex colours (the shader path never does).
  bool uploads_vertex_colours() const;

  const ShaderPlan& plan() const;
  ViewStats stats() const;
  // The vertex and fragment source of the last program VTK built, after its substitutions.
  std::string vertex_source() const;
  std::string fragment_source() const;
  std::string geometry_source() const;  // empty but for flat shading
  // Active uniforms of the last program (glGetActiveUniform): what the compiler kept.
  std::vector<std::string> active_uniforms() const;

  // For overlays and the probe: the scene as last set, its model matrix, and VTK's actor.
  const Scene& scene() const;
  const Material& front() const;
  const Material& back() const;
  glm::dmat4 model() const;
  vtkActor* actor();
  vtkPolyData* const_actor_input() const;  // what the lit actor draws (model coords)
  vtkMatrix4x4* const_actor_matrix() const;
  // The mesh face that triangle `cell` of const_actor_input() belongs to (polygons are drawn
  // as fans, face by face); the mesh's face count for a cell past the last.
  std::size_t face_of_triangle(long long cell) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// What the app's pixel probe shows for one point of the surface: the CPU reference's terms
// there, beside the colour on screen, and where the face and its nearest vertex are in the file.
struct Probe {
  glm::dvec3 world{0}, eye{0};  // the picked point
  glm::dvec3 model{0};          // the same in the mesh's own coordinates (before the transform)
  std::size_t mesh_face = 0;    // the face picked, in mesh.mesh
  std::size_t mesh_vertex = 0;  // its vertex nearest the point (in world space), in mesh.mesh
  FilePlace file;               // both as the file numbers them, and their lines
  glm::dvec3 normal_eye{0};     // the normal the mode lights it with
  bool back = false;            // lit as a back face (two-sided)
  Shade shade;                  // the reference, term by term
  glm::ivec3 screen{0};         // the pixel's colour, 0..255
};

// Picks the surface under window pixel (x, y) (origin bottom left) and evaluates the
// reference there; nullopt off the surface. `mesh` is the one last given to view.set_mesh.
std::optional<Probe> probe(SceneView& view, const LoadedMesh& mesh, vtkRenderWindow* window,
                           int x, int y);

// The scene's own clipping range [near, far] (0 < near < far) on the renderer's camera, each
// plane that cuts nothing the renderer draws (its visible props' bounds, box corners taken
// along the view direction, with 1 % of their depth span to spare) moved up to what it draws.
// The same geometry is clipped, and the depth buffer resolves the drawn depths: a range of
// [1e-6, 1e6] round a mesh 5 away had shown back faces through front ones, and [1e-8, 1e8],
// where float's depth rounds to the far plane, nothing at all.
void apply_clipping_range(vtkRenderer* renderer, double near, double far);

// Frame times for benchmarks: one first frame (which builds any program), then `frames` more,
// each after the camera is marked modified and each waited for (glFinish).
struct FrameTiming {
  double first_ms = 0, frame_ms = 0;  // frame_ms: the mean of the further frames
};
FrameTiming time_frames(vtkRenderWindow* window, vtkRenderer* renderer, int frames);

// The window's last frame as 8-bit RGB, rows from the bottom (as VTK reads them).
std::vector<unsigned char> read_rgb(vtkRenderWindow* window);

// The window's last frame (or an 8-bit image) as a PNG, or a JPEG (quality 95) where `path`
// ends in .jpg or .jpeg, encoded in memory and written through AtomicFile
// (meshio/atomic_file.hpp): whole or not at all, an existing `path` kept on failure, a
// device, FIFO or directory refused. OutputError naming `path` when it cannot be written;
// InputError for another extension.
bool writable_image_format(const std::string& path);
void write_image(vtkRenderWindow* window, const std::string& path);
void write_image(vtkImageData* image, const std::string& path);

}  // namespace meshlit
