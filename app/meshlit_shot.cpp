// meshlit-shot: render a mesh under a scene offscreen (OSMesa, no X server) to a PNG; or a
// list of them (--batch) in one process, or spread over processes (--jobs, --shard).

#include <cstddef>
#include <cstdio>
#include <cstdlib>

#include "app/pages.hpp"
#include "app/shot_batch.hpp"
#include "app/shot_item.hpp"
#include "app/tool_main.hpp"
#include "lighting/vtk_scene.hpp"

using namespace meshlit;

int main(int argc, char** argv) {
  // A shot's memory is mostly touched once, and its page faults were the largest single cost
  // of a 1M-face run: freed memory is kept for reuse, and the heap it comes from is given
  // transparent huge pages where the kernel has 512 MiB of them free (app/pages.hpp;
  // docs/performance.md, "Pages"). 1 GiB of address space covers a shot of about 4M faces; a
  // bigger one goes on in ordinary pages.
  const HugePageHeap heap = reserve_huge_page_heap(
      std::size_t(1) << 30, std::getenv("MESHLIT_HUGE_PAGES"), std::size_t(512) << 20);
  CLI::App app{
      "Renders MESH under a scene (docs/scene-format.md) offscreen to a PNG or JPEG, with the\n"
      "lighting in meshlit's own shaders. Flags override the scene. With no scene, the\n"
      "default camera, headlight and material frame the mesh.\n"
      "--batch LIST -o DIR renders every mesh or scene LIST names (one path a line, relative\n"
      "to LIST's folder; blank lines and # comments skipped) to DIR/<stem>.png (<stem>-2.png\n"
      "for a stem seen before), each as a single call with the same flags would, in one\n"
      "process and GL context; a failing item prints its line and the rest go on, and a\n"
      "summary ends it. --jobs N runs N worker processes; --shard K/N renders items K, K+N,\n"
      "... with the whole list's names (for GNU parallel or a Slurm array: docs/performance.md).\n"
      "Exit codes: 0 ok, 2 usage, 3 bad input (mesh or scene; under --batch, a bad LIST or any\n"
      "item failed), 4 rendering failed, 1 an output that cannot be written (or anything else).\n"
      "MESHLIT_HUGE_PAGES=0 in the environment takes the process's memory in ordinary pages\n"
      "instead of transparent huge pages (docs/performance.md, \"Pages\").",
      "meshlit-shot"};
  ShotOptions o;
  o.huge_pages = name(heap);
  std::string mesh_path, out, batch, shard_text;
  int jobs = 1, report_fd = -1;
  auto* mesh_option = app.add_option("MESH", mesh_path, "mesh file (wins over the scene's \"mesh\")");
  app.add_option("--scene", o.scene_path, "scene file (JSON); under --batch, for its mesh items");
  app.add_option("-o,--output", out,
                 "output image, .png or .jpg/.jpeg (quality 95), written whole or not at all; "
                 "under --batch, the folder (made if missing, as mkdir -p)")
      ->required();
  auto* batch_option =
      app.add_option("--batch", batch, "LIST: a file of mesh or scene paths, one a line")
          ->excludes(mesh_option);
  auto* jobs_option = app.add_option("--jobs", jobs, "under --batch: N worker processes, 1..256")
                          ->check(CLI::Range(1, 256))
                          ->needs(batch_option);
  auto* shard_option =
      app.add_option("--shard", shard_text,
                     "under --batch: K/N, only items K, K+N, K+2N, ... (1 <= K <= N)")
          ->needs(batch_option)
          ->excludes(jobs_option);
  // A --jobs worker's report to its parent: not for users (only with the --shard it is given).
  app.add_option("--report-fd", report_fd)->group("")->needs(shard_option)->check(CLI::Range(3, 1 << 20));
  app.add_option("--size", o.size, "WxH, e.g. 800x600");
  app.add_option("--shading", o.shading, "flat | gouraud | phong")
      ->check(CLI::IsMember({"flat", "gouraud", "phong"}));
  app.add_option("--specular", o.specular, "blinn | phong")->check(CLI::IsMember({"blinn", "phong"}));
  app.add_option("--face-normals", o.face, "newell | cross")
      ->check(CLI::IsMember({"newell", "cross"}));
  app.add_option("--vertex-normals", o.vertex, "uniform | area | angle | max | file")
      ->check(CLI::IsMember({"uniform", "area", "angle", "max", "file"}));
  app.add_option("--crease", o.crease, "crease angle, degrees (0..180)")
      ->check(finite_range(0, 180));
  app.add_option("--samples", o.samples, "multisamples, 0..4 (llvmpipe's maximum is 4)")
      ->check(CLI::Range(0, 4))
      ->capture_default_str();
  app.add_option("--lighting", o.lighting,
                 "shader | cpu (Gouraud colours from the CPU reference, drawn unlit)")
      ->check(CLI::IsMember({"shader", "cpu"}))
      ->capture_default_str();
  auto* turn =
      app.add_option("--turntable", o.frames_turn,
                     "N frames turning the model about the view-up axis (OUT-0001.png ...)")
          ->check(CLI::Range(1, 3600));
  app.add_option("--orbit", o.frames_orbit, "N frames moving the camera around the model")
      ->check(CLI::Range(1, 3600))
      ->excludes(turn);
  app.add_option("--up", o.camera_flags.up,
                 "the up axis: +X, -X, +Y, -Y, +Z, -Z or x,y,z (camera.view_up)");
  app.add_option("--view", o.camera_flags.view, "front | back | left | right | top | bottom | iso")
      ->check(CLI::IsMember({"front", "back", "left", "right", "top", "bottom", "iso"}));
  app.add_option("--azimuth", o.camera_flags.azimuth, "degrees about the view-up, after the view");
  app.add_option("--elevation", o.camera_flags.elevation,
                 "degrees about the camera's right axis, after that");
  app.add_option("--zoom", o.camera_flags.zoom,
                 "> 0: the distance to the focal point is divided by it");
  app.add_flag("--orient", o.orient,
               "wind every component coherently before normals and rendering (closed ones "
               "outward; docs/inspection.md)");
  app.add_option("--show", o.show,
                 std::string("overlays over the surface, comma-separated: ") + kOverlayNames +
                     " (docs/inspection.md)");
  app.add_option("--glyph-scale", o.glyph_scale,
                 "normal glyphs' length, a fraction of the mesh's diagonal")
      ->check(finite_range(1e-9, 1e9))
      ->capture_default_str();
  app.add_option("--background", o.background,
                 "R,G,B, each in [0, 1]: over the scene's background");
  app.add_flag("--mtl", o.mtl,
               "an OBJ's material library (mtllib) fills the material under the scene's "
               "\"material\" (meshlit's extension; off: the format's defaults, "
               "docs/scene-format.md)");
  app.add_flag("--no-specialize", o.no_specialize,
               "one shader holding every feature, for comparison");
  app.add_option("--dump-shaders", o.dump_dir,
                 "write the vertex and fragment source as compiled into DIR (and, with flat "
                 "shading, the geometry shader's)");
  app.add_flag(
      "--stats", o.stats,
      "print one JSON line of stage times (ms) on stdout: read_ms, context_ms (the GL "
      "context), normals_ms, polydata_ms (VTK's arrays filled), scene_ms (the shader "
      "assembled, uniforms), shader_ms (the "
      "first frame less a steady one: building the program), first_frame_ms, frame_ms (mean of "
      "5 more frames), png_ms, total_ms, image_estimate_mib (the memory the image is expected "
      "to need), program_builds (shader programs built for it: 0 when a batch reused one) and "
      "huge_pages (reserved, turned_off, too_few_free or refused: docs/performance.md, "
      "\"Pages\"); "
      "under --batch, a line per item");
  return tool_main(app, argc, argv, [&] {
    if (const std::string bad = o.check(); !bad.empty()) {
      std::fprintf(stderr, "meshlit-shot: %s\n", bad.c_str());
      return int(kExitUsage);
    }
    if (batch.empty()) {
      if (!writable_image_format(out)) {
        std::fprintf(stderr, "meshlit-shot: -o %s: the image must end in .png, .jpg or .jpeg\n",
                     out.c_str());
        return int(kExitUsage);
      }
      ShotRenderer renderer;
      return render_shot(o, ShotItem{mesh_path, o.scene_path, out}, renderer);
    }
    if (o.frames_turn > 0 || o.frames_orbit > 0) {
      // Frame names (stem-0001.png) could be another item's stem: not in a batch.
      std::fprintf(stderr, "meshlit-shot: --turntable and --orbit render one mesh, not a --batch\n");
      return int(kExitUsage);
    }
    // A line per item under --stats, whole even when --jobs workers share the output.
    std::setvbuf(stdout, nullptr, _IOLBF, 0);
    Shard shard;
    if (!shard_text.empty() && !parse_shard(shard_text, shard)) {
      std::fprintf(stderr, "meshlit-shot: --shard: expected K/N with 1 <= K <= N <= 100000, got '%s'\n",
                   printable(shard_text).c_str());
      return int(kExitUsage);
    }
    const std::vector<BatchItem> items = read_batch_list(batch, out);
    make_output_dir(out);
    if (jobs > 1) return run_jobs(argc, argv, items, jobs);
    return run_batch(o, items, shard, report_fd);
  });
}
