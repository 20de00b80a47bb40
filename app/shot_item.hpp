#pragma once
// One meshlit-shot image: the flags (parsed once), the renderer that draws it, and the function
// that turns a mesh or scene into the image. A single call and every item of --batch go
// through render_shot, so that a batch's images cannot differ from single calls'.

#include <memory>
#include <optional>
#include <string>

#include "lighting/camera.hpp"
#include "lighting/model.hpp"
#include "lighting/overlays.hpp"

class vtkGenericOpenGLRenderWindow;

namespace meshlit {

class OffscreenContext;
class SceneView;

// meshlit-shot's flags as given; check() parses what CLI11 leaves as text.
struct ShotOptions {
  std::string scene_path;  // --scene (under a batch, for its mesh items)
  std::string size, shading, specular, face, vertex, dump_dir, show, background;
  std::string lighting = "shader";
  CameraFlags camera_flags;
  double crease = -1;
  double glyph_scale = OverlayFlags{}.glyph_scale;
  int samples = 0, frames_turn = 0, frames_orbit = 0;
  bool no_specialize = false, stats = false, orient = false;
  // --mtl: an OBJ's material library under the scene's material. Off by default: the scene
  // format's material defaults are OpenGL's, whatever the mesh file names.
  bool mtl = false;
  // What reserve_huge_page_heap did at the process's start (app/pages.hpp), for --stats.
  const char* huge_pages = "";

  // Parsed by check():
  int width = 0, height = 0;  // 0: the scene's
  OverlayFlags overlay_flags;
  std::optional<Rgb> background_colour;

  // "" or the one-line usage error of a flag (without the "meshlit-shot: " prefix).
  std::string check();
};

// The GL context and the SceneView in it, made on first use and kept: a batch draws every
// item with them, so a shader program VTK built for one item is reused by the next with the
// same plan, and the context is only resized between items of different sizes.
class ShotRenderer {
 public:
  ShotRenderer();
  ~ShotRenderer();
  ShotRenderer(const ShotRenderer&) = delete;
  ShotRenderer& operator=(const ShotRenderer&) = delete;

  vtkGenericOpenGLRenderWindow* window(int width, int height, int samples);
  SceneView& view();  // valid after window()
  int program_builds() const;  // shader programs VTK built for the view so far

 private:
  std::unique_ptr<OffscreenContext> context_;  // destroyed after the view
  std::unique_ptr<SceneView> view_;
};

// What one image is made of: a mesh (with or without a scene) or a scene naming its mesh.
struct ShotItem {
  std::string mesh_path;   // "" takes the scene's "mesh", relative to the scene
  std::string scene_path;  // "" for the default scene
  std::string out;         // .png or .jpg/.jpeg
};

// Renders `item` with the flags of `o` (checked) and writes it. Returns an exit code (0, or
// kExitUsage after printing a one-line error) or throws what tool_main.hpp reports.
int render_shot(const ShotOptions& o, const ShotItem& item, ShotRenderer& renderer);

}  // namespace meshlit
