// meshlit-bench render: frame times through OSMesa for each shading mode, meshlit's shaders
// beside VTK's stock mapper (its own lighting, one headlight, vtkPolyDataNormals) in the same
// run and at the same multisampling; the 8-light scene specialized and not; and from reading
// the file to the PNG, meshlit's pipeline against the stock one.

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <string>
#include <vector>

#include <vtkActor.h>
#include <vtkCamera.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkNew.h>
#include <vtkPLYReader.h>
#include <vtkPNGWriter.h>
#include <vtkPolyDataMapper.h>
#include <vtkPolyDataNormals.h>
#include <vtkProperty.h>
#include <vtkRenderer.h>
#include <vtkWindowToImageFilter.h>
#include <nlohmann/json.hpp>

#include "app/bench.hpp"
#include "app/offscreen.hpp"
#include "lighting/scene_json.hpp"
#include "lighting/vtk_scene.hpp"
#include "meshio/generators.hpp"
#include "meshio/normals.hpp"
#include "meshio/read.hpp"
#include "meshio/write.hpp"

namespace meshlit {
namespace {

using Clock = std::chrono::steady_clock;
double ms(Clock::time_point t) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t).count();
}

// meshlit's pipeline on `scene` (its size): a fresh context, the mesh, the first frame and
// `frames` more.
FrameTiming meshlit_frames(const LoadedMesh& mesh, const Scene& scene, int samples, bool specialize,
                           int frames) {
  OffscreenContext context(scene.width, scene.height);
  vtkGenericOpenGLRenderWindow* window = context.window();
  window->SetMultiSamples(samples);
  SceneView view;
  window->AddRenderer(view.renderer());
  const Material m = resolve(Material{}, scene.material);
  view.set_mesh(mesh, scene);
  view.set_scene(scene, m, m, specialize);
  return time_frames(window, view.renderer(), frames);
}

// Steady frames of two renderers in one window, taken in turns: frame i of each side is drawn
// within a few milliseconds of the other's, so the machine's swings from minute to minute (a
// third and more here) fall on both sides alike. The pair's order alternates; only the
// renderer being timed draws (SetDraw). Both first frames (program builds) come before.
struct PairedTiming {
  double a_ms = 0, b_ms = 0;  // means over the frames
  double ratio = 0;           // the median of the per-pair ratios a / b
};
PairedTiming paired_frames(vtkRenderWindow* window, vtkRenderer* a, vtkRenderer* b, int frames) {
  auto draw = [&](vtkRenderer* only) {
    a->SetDraw(only == a);
    b->SetDraw(only == b);
    only->GetActiveCamera()->Modified();
    const auto t0 = Clock::now();
    window->Render();
    window->WaitForCompletion();
    return ms(t0);
  };
  draw(a);
  draw(b);
  PairedTiming t;
  std::vector<double> ratios;
  for (int i = 0; i < frames; ++i) {
    double ta, tb;
    if (i % 2 == 0) {
      ta = draw(a);
      tb = draw(b);
    } else {
      tb = draw(b);
      ta = draw(a);
    }
    t.a_ms += ta / frames;
    t.b_ms += tb / frames;
    ratios.push_back(ta / tb);
  }
  std::sort(ratios.begin(), ratios.end());
  const std::size_t n = ratios.size();
  t.ratio = n == 0 ? 0 : n % 2 ? ratios[n / 2] : 0.5 * (ratios[n / 2 - 1] + ratios[n / 2]);
  a->SetDraw(1);
  b->SetDraw(1);
  return t;
}

// VTK's own pipeline as its users write it: the PLY reader, vtkPolyDataNormals (splitting and
// consistency off), the stock mapper with VTK's lighting (one automatic headlight).
struct StockPipeline {
  vtkNew<vtkPLYReader> reader;
  vtkNew<vtkPolyDataNormals> normals;
  vtkNew<vtkPolyDataMapper> mapper;
  vtkNew<vtkActor> actor;
  StockPipeline(vtkRenderer* renderer, const std::string& ply, Shading shading) {
    reader->SetFileName(ply.c_str());
    normals->SetInputConnection(reader->GetOutputPort());
    normals->SplittingOff();
    normals->ConsistencyOff();
    if (shading == Shading::flat) {
      normals->ComputePointNormalsOff();
      normals->ComputeCellNormalsOn();
    }
    mapper->SetInputConnection(normals->GetOutputPort());
    actor->SetMapper(mapper);
    actor->GetProperty()->SetDiffuseColor(0.8, 0.6, 0.3);
    actor->GetProperty()->SetSpecular(0.5);
    actor->GetProperty()->SetSpecularPower(30);
    if (shading == Shading::flat) actor->GetProperty()->SetInterpolationToFlat();
    if (shading == Shading::gouraud) actor->GetProperty()->SetInterpolationToGouraud();
    if (shading == Shading::phong) actor->GetProperty()->SetInterpolationToPhong();
    renderer->AddActor(actor);
    mapper->Update();
    renderer->ResetCamera();
  }
};

const char* kMaterial =
    R"({"material": {"diffuse": [0.8, 0.6, 0.3, 1], "specular": [0.5, 0.5, 0.5, 1], "shininess": 30}})";

}  // namespace

int bench_render(const BenchOptions& o) {
  const int width = 800, height = 600, frames = o.runs;
  const std::string dir = o.dir.empty() ? "/tmp" : o.dir;
  struct Row {
    std::string name;
    double value;
  };
  std::vector<Row> rows;
  std::vector<Row> pair_ratios;  // the median of the per-pair ratios, by case
  auto add = [&](const std::string& name, double v) {
    rows.push_back({name, v});
    if (o.json)
      std::printf(
          "%s\n",
          nlohmann::json{{"bench", "render"}, {"case", name}, {"ms", v}, {"samples", o.samples}}
              .dump()
              .c_str());
  };
  for (std::size_t faces : {std::size_t(20000), o.faces}) {
    const int res = resolution_for_faces(Surface::torus, faces);
    const LoadedMesh mesh = as_loaded(make_surface({Surface::torus, res, false, 1}).mesh, "torus");
    const std::string tag = std::to_string(mesh.mesh.n_faces() / 1000) + "k";
    const std::string ply = dir + "/meshlit-bench-render-" + tag + ".ply";
    write_mesh_file(ply, mesh, face_table(mesh.mesh), nullptr);
    Scene scene = parse_scene(kMaterial, "bench");
    scene.width = width;
    scene.height = height;
    for (Shading shading : {Shading::flat, Shading::gouraud, Shading::phong}) {
      const char* mode = shading == Shading::flat      ? "flat"
                         : shading == Shading::gouraud ? "gouraud"
                                                       : "phong";
      scene.shading = shading;
      {  // meshlit alone: its first frame, which builds the program
        const FrameTiming t = meshlit_frames(mesh, scene, o.samples, true, 0);
        add(tag + " " + mode + " meshlit first frame (with shader build)", t.first_ms);
      }
      // meshlit and VTK's stock mapper (its own lighting) in one window, frames in turns. Flat
      // shading also each way it can light a face (the automatic pick is the goal's row).
      std::vector<std::pair<std::string, FlatLighting>> ways = {{"", FlatLighting::automatic}};
      if (shading == Shading::flat)
        ways.insert(ways.end(), {{", per triangle", FlatLighting::per_triangle},
                                 {", per fragment", FlatLighting::per_fragment}});
      for (const auto& [way, flat_lighting] : ways) {
        OffscreenContext context(width, height);
        vtkGenericOpenGLRenderWindow* window = context.window();
        window->SetMultiSamples(o.samples);
        SceneView view;
        window->AddRenderer(view.renderer());
        const Material m = resolve(Material{}, scene.material);
        view.set_flat_lighting(flat_lighting);
        view.set_mesh(mesh, scene);
        view.set_scene(scene, m, m, true);
        vtkNew<vtkRenderer> renderer;
        window->AddRenderer(renderer);
        StockPipeline stock(renderer, ply, shading);
        const PairedTiming t = paired_frames(window, view.renderer(), renderer, frames);
        std::string name = tag + " " + mode + way;
        if (shading == Shading::flat && way.empty())
          name += view.plan().flat_per_fragment ? " (per fragment)" : " (per triangle)";
        add(name + " meshlit frame", t.a_ms);
        add(name + " stock frame", t.b_ms);
        pair_ratios.push_back({name, t.ratio});
        if (o.json)
          std::printf("%s\n", nlohmann::json{{"bench", "render"},
                                             {"case", name + " frame ratio"},
                                             {"ratio", t.ratio}}
                                  .dump()
                                  .c_str());
      }
    }
    // From the file to the PNG, in this process (no process start): meshlit against stock.
    {
      auto t0 = Clock::now();
      const LoadedMesh read = read_mesh_file(ply);
      OffscreenContext context(width, height);
      vtkGenericOpenGLRenderWindow* window = context.window();
      window->SetMultiSamples(o.samples);
      SceneView view;
      window->AddRenderer(view.renderer());
      scene.shading = Shading::gouraud;
      const Material m = resolve(Material{}, scene.material);
      view.set_mesh(read, scene);
      view.set_scene(scene, m, m, true);
      window->Render();
      write_image(window, dir + "/meshlit-bench-render.png");
      add(tag + " gouraud meshlit file to PNG", ms(t0));
    }
    {
      auto t0 = Clock::now();
      OffscreenContext context(width, height);
      vtkGenericOpenGLRenderWindow* window = context.window();
      window->SetMultiSamples(o.samples);
      vtkNew<vtkRenderer> renderer;
      window->AddRenderer(renderer);
      StockPipeline stock(renderer, ply, Shading::gouraud);
      window->Render();
      write_image(window, dir + "/meshlit-bench-render-stock.png");
      add(tag + " gouraud stock file to PNG", ms(t0));
    }
    std::remove(ply.c_str());
  }
  // Eight lights with spots and two-sided lighting: the specialized shader against one that
  // holds every feature.
  {
    const LoadedMesh mesh = as_loaded(
        make_surface({Surface::torus, resolution_for_faces(Surface::torus, 20000), false, 1}).mesh,
        "torus");
    std::string lights;
    for (int i = 0; i < 8; ++i) {
      const double a = i * 0.785;
      char l[256];
      std::snprintf(
          l, sizeof l, R"(%s{"position": [%.3f, %.3f, 2, %d], "diffuse": [0.3, 0.3, 0.3, 1]%s})",
          i ? ", " : "", 2 * std::cos(a), 2 * std::sin(a), i % 2,
          i % 4 == 1 ? R"(, "spot": {"direction": [0, 0, -1], "cutoff": 40, "exponent": 3})" : "");
      lights += l;
    }
    Scene scene =
        parse_scene(std::string(R"({"shading": "phong", "two_sided": true, "lights": [)") + lights +
                        R"(], "material": {"specular": [0.4, 0.4, 0.4, 1], "shininess": 20}})",
                    "eight lights");
    scene.width = width;
    scene.height = height;
    for (bool specialize : {true, false}) {
      const FrameTiming t = meshlit_frames(mesh, scene, o.samples, specialize, frames);
      add(std::string("8 lights phong two-sided ") +
              (specialize ? "specialized" : "no-specialize") + " frame",
          t.frame_ms);
    }
  }
  if (!o.json) {
    std::printf("render at %dx%d, %d multisamples, mean of %d frames (ms)\n", width, height,
                o.samples, frames);
    for (const Row& r : rows) std::printf("  %-56s %9.2f\n", r.name.c_str(), r.value);
    auto get = [&](const std::string& n) {
      for (const Row& r : rows)
        if (r.name == n) return r.value;
      return 0.0;
    };
    std::printf(
        "ratios (meshlit / stock; issue 12's goals: each steady frame <= 1.0; file to PNG is "
        "in this process, without process start: `meshlit-bench pipeline` measures the goal)\n");
    std::printf("  steady frames: the median of %d per-pair ratios (frames in turns), and "
                "the ratio of the means\n", frames);
    for (const Row& r : pair_ratios)
      std::printf("  %-30s %.2f  (%.2f)\n", r.name.c_str(), r.value,
                  get(r.name + " meshlit frame") / get(r.name + " stock frame"));
    for (const Row& r : rows) {
      const std::size_t at = r.name.find(" gouraud meshlit file to PNG");
      if (at == std::string::npos) continue;
      const std::string base = r.name.substr(0, at);
      std::printf("  %-30s %.2f\n", (base + " file to PNG").c_str(),
                  r.value / get(base + " gouraud stock file to PNG"));
    }
    std::printf("  8 lights: specialized / no-specialize %.2f (goal < 1)\n",
                get("8 lights phong two-sided specialized frame") /
                    get("8 lights phong two-sided no-specialize frame"));
  }
  return 0;
}

}  // namespace meshlit
