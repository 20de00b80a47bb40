// meshlit-bench overlays: the frame time of an orbit around a 1M-face open mesh through
// OSMesa, with no overlay shown and with wireframe and boundary (issue 11's goal: within 1.5x),
// each alone too, so that a miss can be traced to its layer.

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <vtkCamera.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkRenderer.h>
#include <nlohmann/json.hpp>

#include "app/bench.hpp"
#include "app/offscreen.hpp"
#include "lighting/overlays.hpp"
#include "lighting/scene_json.hpp"
#include "lighting/vtk_scene.hpp"
#include "meshio/generators.hpp"
#include "meshio/info.hpp"
#include "meshio/read.hpp"

namespace meshlit {
namespace {

using Clock = std::chrono::steady_clock;
double ms(Clock::time_point t) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t).count();
}

// The torus with holes punched in it (faces whose centroid is near one of 20 x 8 points
// spread over it): open, so that the boundary layer has loops to draw, about 1.5 % of its
// faces gone.
LoadedMesh holed_torus(std::size_t faces) {
  const Mesh torus =
      make_surface({Surface::torus, resolution_for_faces(Surface::torus, faces * 1016 / 1000),
                    false, 1})
          .mesh;
  std::vector<std::array<double, 3>> p;
  for (auto v : torus.vertices())
    p.push_back({torus.point(v)[0], torus.point(v)[1], torus.point(v)[2]});
  std::vector<std::vector<int>> f;
  for (auto fh : torus.faces()) {
    std::vector<int> ids;
    double c[3] = {0, 0, 0};
    for (auto v : torus.fv_range(fh)) {
      ids.push_back(v.idx());
      for (int k = 0; k < 3; ++k) c[k] += torus.point(v)[k] / 3;
    }
    const double u = std::atan2(c[1], c[0]), w = std::atan2(c[2], std::hypot(c[0], c[1]) - 1);
    if (std::sin(20 * u) * std::sin(8 * w) < 0.985) f.push_back(ids);
  }
  return mesh_from_polygons(p, f, "holed torus");
}

struct OrbitTiming {
  double first_ms = 0, median_ms = 0, mean_ms = 0;
};

// An orbit as the app draws it: before each frame the camera turns about the view-up axis,
// the overlays are brought up to date (nothing to rebuild: they depend on the mesh, not the
// camera), and the frame is waited for.
OrbitTiming orbit(const LoadedMesh& mesh, const Scene& scene, const OverlayFlags& flags,
                  int samples, int frames) {
  OffscreenContext context(scene.width, scene.height);
  vtkGenericOpenGLRenderWindow* window = context.window();
  window->SetMultiSamples(samples);
  SceneView view;
  window->AddRenderer(view.renderer());
  const Material m = resolve(Material{}, scene.material);
  view.set_mesh(mesh, scene);
  view.set_scene(scene, m, m, true);
  Overlays overlays(view.renderer());
  overlays.set_mesh(mesh);
  OrbitTiming t;
  auto t0 = Clock::now();
  overlays.update(view, flags);
  window->Render();
  window->WaitForCompletion();
  t.first_ms = ms(t0);
  std::vector<double> each;
  vtkCamera* cam = view.renderer()->GetActiveCamera();
  for (int k = 0; k < frames; ++k) {
    t0 = Clock::now();
    cam->Azimuth(360.0 / frames);
    view.renderer()->ResetCameraClippingRange();
    overlays.update(view, flags);
    window->Render();
    window->WaitForCompletion();
    each.push_back(ms(t0));
  }
  for (double e : each) t.mean_ms += e / frames;
  std::sort(each.begin(), each.end());
  t.median_ms = each[each.size() / 2];
  return t;
}

}  // namespace

int bench_overlays(const BenchOptions& o) {
  const int width = 800, height = 600, frames = 4 * o.runs;
  const auto t0 = Clock::now();
  const LoadedMesh mesh = holed_torus(o.faces);
  const double build_ms = ms(t0);
  const MeshTopology topo = mesh_topology(mesh);
  Scene scene = parse_scene(R"({"material": {"diffuse": [0.8, 0.6, 0.3, 1],
                                              "specular": [0.5, 0.5, 0.5, 1], "shininess": 30}})",
                            "bench");
  scene.width = width;
  scene.height = height;
  struct Case {
    const char* name;
    const char* show;
    OrbitTiming t;
  };
  std::vector<Case> cases = {{"none", "", {}},
                             {"wireframe+boundary", "wireframe,boundary", {}},
                             {"wireframe", "wireframe", {}},
                             {"boundary", "boundary", {}}};
  // Three rounds of every case in turn, each case's fastest round kept: on a shared 2-core
  // machine one round's median moved by up to 30 % between runs.
  for (int round = 0; round < 3; ++round)
    for (Case& c : cases) {
      OverlayFlags f;
      parse_overlay_list(c.show, f);
      const OrbitTiming t = orbit(mesh, scene, f, o.samples, frames);
      if (round == 0 || t.median_ms < c.t.median_ms) c.t = t;
    }
  for (const Case& c : cases) {
    if (o.json)
      std::printf("%s\n", nlohmann::json{{"bench", "overlays"},
                                         {"case", c.name},
                                         {"faces", mesh.mesh.n_faces()},
                                         {"first_ms", c.t.first_ms},
                                         {"median_ms", c.t.median_ms},
                                         {"mean_ms", c.t.mean_ms},
                                         {"ratio", c.t.median_ms / cases[0].t.median_ms},
                                         {"samples", o.samples}}
                              .dump()
                              .c_str());
  }
  if (!o.json) {
    std::printf(
        "overlays: orbit around a torus of %zu triangles with %zu holes (%zu boundary edges, "
        "built in %.0f ms), %dx%d, %d multisamples, %d frames %.0f degrees apart, the fastest of 3 "
        "rounds\n",
        std::size_t(mesh.mesh.n_faces()), topo.boundary_loops, topo.boundary_edges.size(),
        build_ms, width, height, o.samples, frames, 360.0 / frames);
    std::printf("  %-20s %12s %12s %12s %8s\n", "shown", "first (ms)", "median (ms)", "mean (ms)",
                "ratio");
    for (const Case& c : cases)
      std::printf("  %-20s %12.1f %12.1f %12.1f %8.2f\n", c.name, c.t.first_ms, c.t.median_ms,
                  c.t.mean_ms, c.t.median_ms / cases[0].t.median_ms);
    std::printf("ratio wireframe+boundary / none (median frame): %.2f (goal <= 1.5)\n",
                cases[1].t.median_ms / cases[0].t.median_ms);
  }
  return 0;
}

}  // namespace meshlit
