#pragma once
// The image checks' one way to get meshlit's picture of a scene: offscreen through OSMesa with
// the real SceneView, as meshlit-shot draws it (no multisampling), and to save an image.

#include <algorithm>
#include <string>
#include <vector>

#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPNGWriter.h>
#include <vtkRenderer.h>

#include "app/offscreen.hpp"
#include "contract.hpp"
#include "lighting/vtk_scene.hpp"
#include "meshio/mesh.hpp"

namespace meshlit::test {

struct Rendered {
  std::vector<unsigned char> rgb;  // rows from the bottom, as VTK reads them
  int program_builds = 0;
};

// A scene drawn once and kept, for checks that go on to probe, read back or write the window.
// `cpu`: the CPU reference's vertex colours (SceneView::set_cpu_lighting) instead of shaders.
struct OffscreenScene {
  meshlit::OffscreenContext context;
  meshlit::SceneView view;
  // `flat`: where flat shading lights a face (SceneView::set_flat_lighting); `specialize`:
  // set_scene's; `samples`: the window's multisamples (0, meshlit-shot's default).
  OffscreenScene(const meshlit::LoadedMesh& mesh, const meshlit::Scene& s, bool cpu = false,
                 meshlit::FlatLighting flat = meshlit::FlatLighting::automatic,
                 bool specialize = true, int samples = 0)
      : context(s.width, s.height) {
    vtkGenericOpenGLRenderWindow* w = window();
    w->SetMultiSamples(samples);
    w->AddRenderer(view.renderer());
    view.set_cpu_lighting(cpu);
    view.set_flat_lighting(flat);
    const meshlit::Material front = meshlit::resolve(meshlit::Material{}, s.material),
                            back = meshlit::resolve(front, s.back_material);
    view.set_mesh(mesh, s);
    view.set_scene(s, front, back, specialize);
    w->Render();
  }
  vtkGenericOpenGLRenderWindow* window() { return context.window(); }
  std::vector<unsigned char> rgb() { return meshlit::read_rgb(window()); }
};

inline Rendered render_offscreen(
    const meshlit::LoadedMesh& mesh, const meshlit::Scene& s,
    meshlit::FlatLighting flat = meshlit::FlatLighting::automatic) {
  OffscreenScene drawn(mesh, s, false, flat);
  return {drawn.rgb(), drawn.view.stats().program_builds};
}

// 8-bit RGB rows from the bottom, as a PNG (for the images a failing check leaves behind).
inline void write_rgb_png(const std::string& path, const std::vector<unsigned char>& rgb, int w,
                          int h) {
  vtkNew<vtkImageData> data;
  data->SetDimensions(w, h, 1);
  data->AllocateScalars(VTK_UNSIGNED_CHAR, 3);
  std::copy(rgb.begin(), rgb.end(), static_cast<unsigned char*>(data->GetScalarPointer()));
  vtkNew<vtkPNGWriter> writer;
  writer->SetFileName(path.c_str());
  writer->SetInputData(data);
  writer->Write();
}

// The mesh's points, for the contract's camera.
inline std::vector<contract::V3> points_of(const meshlit::Mesh& m) {
  std::vector<contract::V3> p;
  for (auto v : m.vertices()) p.push_back({m.point(v)[0], m.point(v)[1], m.point(v)[2]});
  return p;
}

}  // namespace meshlit::test
