// render_shot: one meshlit-shot image, for a single call and for each item of a batch.

#include "app/shot_item.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>

#include <vtkCamera.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkRenderer.h>
#include <glm/vec3.hpp>
#include <nlohmann/json.hpp>

#include "app/offscreen.hpp"
#include "app/tool_main.hpp"
#include "lighting/mtl.hpp"
#include "lighting/scene_json.hpp"
#include "lighting/vtk_scene.hpp"
#include "meshio/atomic_file.hpp"
#include "meshio/orient.hpp"
#include "meshio/read.hpp"

namespace meshlit {
namespace fs = std::filesystem;

namespace {

using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point t) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t).count();
}

// Frame k (from 1) of --turntable/--orbit: OUT-0001.png ...
std::string frame_path(const std::string& out, int k) {
  char number[32];
  std::snprintf(number, sizeof number, "-%04d", k);
  return fs::path(out).replace_extension().string() + number + fs::path(out).extension().string();
}

int usage(const std::string& line) {
  std::fprintf(stderr, "meshlit-shot: %s\n", line.c_str());
  return int(kExitUsage);
}

}  // namespace

std::string ShotOptions::check() {
  if (!size.empty() && !parse_size(size, width, height))
    return "--size: expected WxH with each 1..16384, got '" + size + "'";
  overlay_flags = OverlayFlags{};
  overlay_flags.glyph_scale = glyph_scale;
  if (std::string bad = parse_overlay_list(show, overlay_flags); !bad.empty()) return bad;
  if (!background.empty()) {
    Rgb c;
    if (std::string bad = parse_background(background, c); !bad.empty()) return bad;
    background_colour = c;
  }
  Camera any;  // the flags' checks do not depend on the camera they change
  return apply_camera_flags(camera_flags, any);
}

ShotRenderer::ShotRenderer() = default;
ShotRenderer::~ShotRenderer() {
  view_.reset();
  context_.reset();
}

vtkGenericOpenGLRenderWindow* ShotRenderer::window(int width, int height, int samples) {
  if (!context_) {
    context_ = std::make_unique<OffscreenContext>(width, height, false, samples);
    context_->window()->SetMultiSamples(samples);
    view_ = std::make_unique<SceneView>();
    context_->window()->AddRenderer(view_->renderer());
  } else {
    context_->resize(width, height, samples);
  }
  return context_->window();
}

SceneView& ShotRenderer::view() {
  return *view_;
}

int ShotRenderer::program_builds() const {
  return view_ ? view_->stats().program_builds : 0;
}

int render_shot(const ShotOptions& o, const ShotItem& item, ShotRenderer& renderer) {
  const auto start = Clock::now();
  Scene scene;
  std::string scene_dir = ".";
  if (!item.scene_path.empty()) {
    scene = read_scene_file(item.scene_path);
    scene_dir = fs::path(item.scene_path).parent_path().string();
    if (scene_dir.empty()) scene_dir = ".";
  }
  if (o.width > 0) {
    scene.width = o.width;
    scene.height = o.height;
  }
  if (!o.shading.empty())
    scene.shading = o.shading == "flat"    ? Shading::flat
                    : o.shading == "phong" ? Shading::phong
                                           : Shading::gouraud;
  if (!o.specular.empty())
    scene.specular = o.specular == "phong" ? Highlight::phong : Highlight::blinn;
  if (!o.face.empty())
    scene.normals.face = o.face == "cross" ? FaceNormalSource::cross : FaceNormalSource::newell;
  if (!o.vertex.empty())
    scene.normals.vertex = o.vertex == "area"    ? VertexNormalSource::area
                           : o.vertex == "angle" ? VertexNormalSource::angle
                           : o.vertex == "max"   ? VertexNormalSource::max
                           : o.vertex == "file"  ? VertexNormalSource::file
                                                 : VertexNormalSource::uniform;
  if (o.crease >= 0) scene.normals.crease_angle_degrees = o.crease;
  if (o.background_colour) scene.background = *o.background_colour;
  if (const std::string bad = apply_camera_flags(o.camera_flags, scene.camera); !bad.empty())
    return usage(bad);
  // An output that cannot be written (a device, a FIFO, a folder, a missing folder) is
  // refused before any work; AtomicFile checks again when it writes.
  check_output(o.frames_turn > 0 || o.frames_orbit > 0 ? frame_path(item.out, 1) : item.out);
  // The shader folder is made before the image is written: one and the same path would leave
  // a folder where the image was to go, and the image refused.
  if (!o.dump_dir.empty()) {
    std::error_code e1, e2;
    if (fs::weakly_canonical(o.dump_dir, e1) == fs::weakly_canonical(item.out, e2) && !e1 && !e2)
      return usage("--dump-shaders " + printable(o.dump_dir) + " is the output image's path");
  }
  std::string mesh_path = item.mesh_path;
  if (mesh_path.empty()) {
    if (scene.mesh.empty())
      return usage((item.scene_path.empty() ? "" : printable(item.scene_path) + ": ") +
                   "no mesh: give MESH or a scene with \"mesh\"");
    mesh_path = (fs::path(scene_dir) / scene.mesh).string();
  }

  auto t = Clock::now();
  // Built in place: OpenMesh's mesh has no move constructor (its classes declare virtual
  // destructors), so make_unique's forwarded temporary was a deep copy, 150 MB at 1M faces.
  // A `new` from the prvalue constructs the object where it is to live.
  std::unique_ptr<LoadedMesh> loaded(new LoadedMesh(read_mesh_file(mesh_path)));
  LoadedMesh& mesh = *loaded;
  if (o.orient) orient_mesh(mesh);
  const double read_ms = ms_since(t);
  // With --mtl, an OBJ's material library fills the material and the scene's fields override
  // it; without, the format's defaults stand (a reference renderer of the format ignores MTL).
  MaterialOverrides from_file;
  if (o.mtl && !mesh.material_library.empty()) {
    const std::string mtl = material_library_path(mesh_path, mesh.material_library);
    if (!mtl.empty())
      from_file = read_mtl_for(mesh_path, mtl);
    else
      std::fprintf(stderr,
                   "meshlit-shot: %s: material library %s not found; default material used\n",
                   printable(mesh_path).c_str(), printable(mesh.material_library).c_str());
  }
  const Material front = resolve(Material{}, layered(from_file, scene.material));
  const Material back = resolve(front, scene.back_material);
  if (o.lighting == "cpu") {
    if (scene.two_sided)
      return usage("--lighting cpu is one-sided: " +
                   (item.scene_path.empty() ? std::string("the scene")
                                            : printable(item.scene_path)) +
                   " has two_sided true");
    scene.shading = Shading::gouraud;  // lighting at the vertices is what the CPU path does
  }

  t = Clock::now();
  vtkGenericOpenGLRenderWindow* window = renderer.window(scene.width, scene.height, o.samples);
  const double context_ms = ms_since(t);
  SceneView& view = renderer.view();
  view.set_cpu_lighting(o.lighting == "cpu");
  const int builds_before = view.stats().program_builds;
  t = Clock::now();
  view.set_mesh(mesh, scene);
  const double normals_ms = view.stats().normals_ms;
  const double polydata_ms = ms_since(t) - normals_ms;
  t = Clock::now();
  view.set_scene(scene, front, back, !o.no_specialize);
  const double scene_ms = ms_since(t);
  // VTK has its own copy of what it draws now. Unless an overlay draws from the mesh, the
  // mesh goes before the first frame, whose buffers make the peak (docs/performance.md).
  const bool overlays_need_mesh = o.overlay_flags.any();
  Overlays overlays(view.renderer());
  if (overlays_need_mesh) overlays.set_mesh(mesh);
  overlays.update(view, o.overlay_flags);
  // A mesh whose vertices all coincide has only zero-area faces: nothing is rasterized, VTK
  // then builds no program, and the image is the background, as for a mesh out of view.
  bool one_point = true;
  {
    const Vec3d* pts = mesh.mesh.points();
    for (std::size_t i = 1; i < mesh.mesh.n_vertices() && one_point; ++i)
      one_point = pts[i] == pts[0];
  }
  if (!overlays_need_mesh) loaded.reset();
  t = Clock::now();
  window->Render();
  const double first_ms = ms_since(t);
  if (view.stats().program_failed)
    throw RenderError("the GL did not compile meshlit's shader program for this scene (its log "
                      "is above)");
  if (o.lighting == "shader" && view.stats().program_builds == 0 && !one_point)
    throw RenderError("the shader program was never built");
  double frame_ms = 0;
  if (o.stats) {
    // Five more frames of the same view (the first of them is rendered again, not rebuilt).
    frame_ms = time_frames(window, view.renderer(), 5).frame_ms;
  }
  if (!o.dump_dir.empty()) {  // DIR is created if missing; each file written whole or not at all
    std::error_code ec;
    fs::create_directories(o.dump_dir, ec);
    if (ec) throw OutputError(o.dump_dir, "cannot create the folder: " + ec.message());
    write_file_atomically((fs::path(o.dump_dir) / "vertex.glsl").string(), view.vertex_source());
    write_file_atomically((fs::path(o.dump_dir) / "fragment.glsl").string(),
                          view.fragment_source());
    if (!view.geometry_source().empty())  // flat shading lights in a geometry stage
      write_file_atomically((fs::path(o.dump_dir) / "geometry.glsl").string(),
                            view.geometry_source());
  }

  t = Clock::now();
  if (o.frames_turn <= 0 && o.frames_orbit <= 0) {
    write_image(window, item.out);
  } else {
    // N frames OUT-0001.png ...: the camera as framed for the first stays put (turntable) or
    // circles the focal point about the view-up axis (orbit).
    vtkCamera* cam = view.renderer()->GetActiveCamera();
    Scene fixed = scene;
    glm::dvec3 p, fp, up;
    cam->GetPosition(&p.x);
    cam->GetFocalPoint(&fp.x);
    cam->GetViewUp(&up.x);
    fixed.camera.position = p;
    fixed.camera.focal_point = fp;
    fixed.camera.view_up = up;
    // The scene's own clipping range, or none: each turned frame is then fitted to the mesh
    // as it is turned (the first frame's range, kept, had cut the others: a bar turned 90°
    // was drawn black, a review).
    fixed.camera.clipping_range = scene.camera.clipping_range;
    const int n = std::max(o.frames_turn, o.frames_orbit);
    // Every turned frame's scene is checked before the first frame is written (the 1e18 reach
    // is the turned mesh's): a frame refused after others were written left them behind.
    if (o.frames_turn > 0)
      for (int k = 1; k < n; ++k) {
        Scene turned_scene = fixed;
        turned_scene.transform = turned(fixed.transform, fp, up, 360.0 * k / n);
        view.set_scene(turned_scene, front, back, !o.no_specialize);
      }
    for (int k = 0; k < n; ++k) {
      const double degrees = 360.0 * k / n;
      if (o.frames_turn > 0) {
        Scene turned_scene = fixed;
        turned_scene.transform = turned(fixed.transform, fp, up, degrees);
        view.set_scene(turned_scene, front, back, !o.no_specialize);
      } else if (k > 0) {
        cam->Azimuth(360.0 / n);
        if (const auto& range = scene.camera.clipping_range)
          apply_clipping_range(view.renderer(), (*range)[0], (*range)[1]);
        else
          view.renderer()->ResetCameraClippingRange();
      }
      overlays.update(view, o.overlay_flags);
      window->Render();
      write_image(window, frame_path(item.out, k + 1));
    }
  }
  const double png_ms = ms_since(t);
  if (o.stats)
    std::printf("%s\n",
                nlohmann::json{
                    {"read_ms", read_ms},
                    {"context_ms", context_ms},
                    {"normals_ms", normals_ms},
                    {"polydata_ms", polydata_ms},
                    {"scene_ms", scene_ms},
                    {"shader_ms", std::max(0.0, first_ms - frame_ms)},
                    {"first_frame_ms", first_ms},
                    {"frame_ms", frame_ms},
                    {"png_ms", png_ms},
                    {"image_estimate_mib",
                     image_memory_bytes(scene.width, scene.height, o.samples) / (1 << 20)},
                    {"program_builds", view.stats().program_builds - builds_before},
                    {"huge_pages", o.huge_pages},
                    {"total_ms", ms_since(start)}}
                    .dump()
                    .c_str());
  return int(kExitOk);
}

}  // namespace meshlit
