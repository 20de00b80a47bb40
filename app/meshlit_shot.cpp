// meshlit-shot: render a mesh under a scene offscreen (OSMesa, no X server) to a PNG.

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <optional>

#include <unistd.h>
#include <vtkCamera.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPNGWriter.h>
#include <vtkRenderer.h>
#include <vtkWindowToImageFilter.h>
#include <glm/vec3.hpp>
#include <nlohmann/json.hpp>

#include "app/offscreen.hpp"
#include "app/tool_main.hpp"
#include "lighting/camera.hpp"
#include "lighting/model.hpp"
#include "lighting/mtl.hpp"
#include "lighting/overlays.hpp"
#include "lighting/scene_json.hpp"
#include "lighting/vtk_scene.hpp"
#include "meshio/atomic_file.hpp"
#include "meshio/orient.hpp"
#include "meshio/read.hpp"

using namespace meshlit;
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

}  // namespace

int main(int argc, char** argv) {
  const auto start = Clock::now();
  CLI::App app{
      "Renders MESH under a scene (docs/scene-format.md) offscreen to a PNG or JPEG, with the\n"
      "lighting in meshlit's own shaders. Flags override the scene. With no scene, the\n"
      "default camera, headlight and material frame the mesh.\n"
      "Exit codes: 0 ok, 2 usage, 3 bad input (mesh or scene), 4 rendering failed,\n"
      "1 an output that cannot be written (or anything else).",
      "meshlit-shot"};
  std::string mesh_path, scene_path, out, size, shading, specular, face, vertex, dump_dir;
  CameraFlags camera_flags;
  double crease = -1;
  int samples = 0, frames_turn = 0, frames_orbit = 0;
  bool no_specialize = false, stats = false, orient = false;
  std::string lighting = "shader";
  std::string show, background;
  double glyph_scale = OverlayFlags{}.glyph_scale;
  app.add_option("MESH", mesh_path, "mesh file (wins over the scene's \"mesh\")");
  app.add_option("--scene", scene_path, "scene file (JSON)");
  app.add_option("-o,--output", out,
                 "output image, .png or .jpg/.jpeg (quality 95), written whole or not at all")
      ->required();
  app.add_option("--size", size, "WxH, e.g. 800x600");
  app.add_option("--shading", shading, "flat | gouraud | phong")
      ->check(CLI::IsMember({"flat", "gouraud", "phong"}));
  app.add_option("--specular", specular, "blinn | phong")->check(CLI::IsMember({"blinn", "phong"}));
  app.add_option("--face-normals", face, "newell | cross")
      ->check(CLI::IsMember({"newell", "cross"}));
  app.add_option("--vertex-normals", vertex, "uniform | area | angle | max | file")
      ->check(CLI::IsMember({"uniform", "area", "angle", "max", "file"}));
  app.add_option("--crease", crease, "crease angle, degrees (0..180)")
      ->check(finite_range(0, 180));
  app.add_option("--samples", samples, "multisamples, 0..4 (llvmpipe's maximum is 4)")
      ->check(CLI::Range(0, 4))
      ->capture_default_str();
  app.add_option("--lighting", lighting,
                 "shader | cpu (Gouraud colours from the CPU reference, drawn unlit)")
      ->check(CLI::IsMember({"shader", "cpu"}))
      ->capture_default_str();
  auto* turn =
      app.add_option("--turntable", frames_turn,
                     "N frames turning the model about the view-up axis (OUT-0001.png ...)")
          ->check(CLI::Range(1, 3600));
  app.add_option("--orbit", frames_orbit, "N frames moving the camera around the model")
      ->check(CLI::Range(1, 3600))
      ->excludes(turn);
  app.add_option("--up", camera_flags.up, "the up axis: +X, -X, +Y, -Y, +Z, -Z or x,y,z (camera.view_up)");
  app.add_option("--view", camera_flags.view, "front | back | left | right | top | bottom | iso")
      ->check(CLI::IsMember({"front", "back", "left", "right", "top", "bottom", "iso"}));
  app.add_option("--azimuth", camera_flags.azimuth, "degrees about the view-up, after the view");
  app.add_option("--elevation", camera_flags.elevation, "degrees about the camera's right axis, after that");
  app.add_option("--zoom", camera_flags.zoom, "> 0: the distance to the focal point is divided by it");
  app.add_flag("--orient", orient,
               "wind every component coherently before normals and rendering (closed ones "
               "outward; docs/inspection.md)");
  app.add_option("--show", show,
                 std::string("overlays over the surface, comma-separated: ") + kOverlayNames +
                     " (docs/inspection.md)");
  app.add_option("--glyph-scale", glyph_scale,
                 "normal glyphs' length, a fraction of the mesh's diagonal")
      ->check(finite_range(1e-9, 1e9))
      ->capture_default_str();
  app.add_option("--background", background, "R,G,B, each in [0, 1]: over the scene's background");
  app.add_flag("--no-specialize", no_specialize,
               "one shader holding every feature, for comparison");
  app.add_option("--dump-shaders", dump_dir,
                 "write the vertex and fragment source as compiled into DIR");
  app.add_flag(
      "--stats", stats,
      "print one JSON line of stage times (ms) on stdout: read_ms, context_ms (the GL "
      "context), normals_ms, polydata_ms (VTK's arrays filled), scene_ms (the shader "
      "assembled, uniforms), shader_ms (the "
      "first "
      "frame less a steady one: building the program), first_frame_ms, frame_ms (mean of 5 more "
      "frames), png_ms, total_ms, and image_estimate_mib (the memory the image is expected to "
      "need)");
  return tool_main(app, argc, argv, [&] {
    Scene scene;
    std::string scene_dir = ".";
    if (!scene_path.empty()) {
      scene = read_scene_file(scene_path);
      scene_dir = fs::path(scene_path).parent_path().string();
      if (scene_dir.empty()) scene_dir = ".";
    }
    if (!size.empty()) {
      int w = 0, h = 0;
      if (!parse_size(size, w, h)) {
        std::fprintf(stderr, "meshlit-shot: --size: expected WxH with each 1..16384, got '%s'\n",
                     size.c_str());
        return int(kExitUsage);
      }
      scene.width = w;
      scene.height = h;
    }
    if (!shading.empty())
      scene.shading = shading == "flat"    ? Shading::flat
                      : shading == "phong" ? Shading::phong
                                           : Shading::gouraud;
    if (!specular.empty())
      scene.specular = specular == "phong" ? Highlight::phong : Highlight::blinn;
    if (!face.empty())
      scene.normals.face = face == "cross" ? FaceNormalSource::cross : FaceNormalSource::newell;
    if (!vertex.empty())
      scene.normals.vertex = vertex == "area"    ? VertexNormalSource::area
                             : vertex == "angle" ? VertexNormalSource::angle
                             : vertex == "max"   ? VertexNormalSource::max
                             : vertex == "file"  ? VertexNormalSource::file
                                                 : VertexNormalSource::uniform;
    if (crease >= 0) scene.normals.crease_angle_degrees = crease;
    OverlayFlags overlay_flags;
    overlay_flags.glyph_scale = glyph_scale;
    for (const std::string& bad : {parse_overlay_list(show, overlay_flags),
                                   background.empty() ? std::string()
                                                      : parse_background(background, scene.background)})
      if (!bad.empty()) {
        std::fprintf(stderr, "meshlit-shot: %s\n", bad.c_str());
        return int(kExitUsage);
      }
    if (const std::string bad = apply_camera_flags(camera_flags, scene.camera); !bad.empty()) {
      std::fprintf(stderr, "meshlit-shot: %s\n", bad.c_str());
      return int(kExitUsage);
    }
    if (!writable_image_format(out)) {
      std::fprintf(stderr, "meshlit-shot: -o %s: the image must end in .png, .jpg or .jpeg\n",
                   out.c_str());
      return int(kExitUsage);
    }
    // An output that cannot be written (a device, a FIFO, a folder, a missing folder) is
    // refused before any work; AtomicFile checks again when it writes.
    check_output(frames_turn > 0 || frames_orbit > 0 ? frame_path(out, 1) : out);
    if (mesh_path.empty()) {
      if (scene.mesh.empty()) {
        std::fprintf(stderr, "meshlit-shot: no mesh: give MESH or a scene with \"mesh\"\n");
        return int(kExitUsage);
      }
      mesh_path = (fs::path(scene_dir) / scene.mesh).string();
    }

    auto t = Clock::now();
    LoadedMesh mesh = read_mesh_file(mesh_path);
    if (orient) orient_mesh(mesh);
    const double read_ms = ms_since(t);
    // An OBJ's material library fills the material; the scene's fields override it.
    MaterialOverrides from_file;
    if (!mesh.material_library.empty()) {
      const std::string mtl = (fs::path(mesh_path).parent_path() / mesh.material_library).string();
      if (fs::exists(mtl))
        from_file = read_mtl_file(mtl);
      else
        std::fprintf(stderr,
                     "meshlit-shot: %s: material library %s not found; default material used\n",
                     mesh_path.c_str(), mtl.c_str());
    }
    const Material front = resolve(Material{}, layered(from_file, scene.material));
    const Material back = resolve(front, scene.back_material);

    t = Clock::now();
    OffscreenContext context(scene.width, scene.height, false, samples);
    const double context_ms = ms_since(t);
    vtkGenericOpenGLRenderWindow* window = context.window();
    window->SetMultiSamples(samples);
    SceneView view;
    window->AddRenderer(view.renderer());
    if (lighting == "cpu") {
      if (scene.two_sided) {
        std::fprintf(stderr,
                     "meshlit-shot: --lighting cpu is one-sided: the scene has two_sided true\n");
        return int(kExitUsage);
      }
      scene.shading = Shading::gouraud;  // lighting at the vertices is what the CPU path does
      view.set_cpu_lighting(true);
    }
    t = Clock::now();
    view.set_mesh(mesh, scene);
    const double normals_ms = view.stats().normals_ms;
    const double polydata_ms = ms_since(t) - normals_ms;
    t = Clock::now();
    view.set_scene(scene, front, back, !no_specialize);
    const double scene_ms = ms_since(t);
    Overlays overlays(view.renderer());
    overlays.set_mesh(mesh);
    overlays.update(view, overlay_flags);
    t = Clock::now();
    window->Render();
    const double first_ms = ms_since(t);
    if (lighting == "shader" && view.stats().program_builds == 0)
      throw RenderError("the shader program was never built");
    double frame_ms = 0;
    if (stats) {
      // Five more frames of the same view (the first of them is rendered again, not rebuilt).
      frame_ms = time_frames(window, view.renderer(), 5).frame_ms;
    }
    if (!dump_dir.empty()) {  // DIR is created if missing; each file written whole or not at all
      std::error_code ec;
      fs::create_directories(dump_dir, ec);
      if (ec) throw OutputError(dump_dir, "cannot create the folder: " + ec.message());
      write_file_atomically((fs::path(dump_dir) / "vertex.glsl").string(), view.vertex_source());
      write_file_atomically((fs::path(dump_dir) / "fragment.glsl").string(),
                            view.fragment_source());
    }

    t = Clock::now();
    if (frames_turn <= 0 && frames_orbit <= 0) {
      write_image(window, out);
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
      double range[2];
      cam->GetClippingRange(range);
      fixed.camera.clipping_range = std::array<double, 2>{range[0], range[1]};
      const int n = std::max(frames_turn, frames_orbit);
      for (int k = 0; k < n; ++k) {
        const double degrees = 360.0 * k / n;
        if (frames_turn > 0) {
          Scene turned_scene = fixed;
          turned_scene.transform = turned(fixed.transform, fp, up, degrees);
          view.set_scene(turned_scene, front, back, !no_specialize);
        } else if (k > 0) {
          cam->Azimuth(360.0 / n);
          view.renderer()->ResetCameraClippingRange();
        }
        overlays.update(view, overlay_flags);
        window->Render();
        write_image(window, frame_path(out, k + 1));
      }
    }
    const double png_ms = ms_since(t);
    if (stats)
      std::printf("%s\n", nlohmann::json{{"read_ms", read_ms},
                                         {"context_ms", context_ms},
                                         {"normals_ms", normals_ms},
                                         {"polydata_ms", polydata_ms},
                                         {"scene_ms", scene_ms},
                                         {"shader_ms", std::max(0.0, first_ms - frame_ms)},
                                         {"first_frame_ms", first_ms},
                                         {"frame_ms", frame_ms},
                                         {"png_ms", png_ms},
                                         {"image_estimate_mib",
                                          image_memory_bytes(scene.width, scene.height, samples) /
                                              (1 << 20)},
                                         {"total_ms", ms_since(start)}}
                              .dump()
                              .c_str());
    return int(kExitOk);
  });
}
