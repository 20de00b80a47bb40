// meshlit-study: what each accuracy choice buys and costs, measured on the same work in one run.
// The measuring is lighting/study.hpp's; this command renders for it through OSMesa, shows the
// progress, and writes the CSV, the plots (VTK's charts offscreen), the heat maps and the report.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <optional>
#include <sstream>

#include <vtkActor.h>
#include <vtkAxis.h>
#include <vtkCamera.h>
#include <vtkCellArray.h>
#include <vtkChartXY.h>
#include <vtkContextScene.h>
#include <vtkContextView.h>
#include <vtkFloatArray.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPen.h>
#include <vtkPlot.h>
#include <vtkPlotLine.h>
#include <vtkPlotPoints.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkPolyDataNormals.h>
#include <vtkRenderer.h>
#include <vtkTable.h>
#include <vtkTextProperty.h>
#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>

#include "app/offscreen.hpp"
#include "app/tool_main.hpp"
#include "lighting/exact.hpp"
#include "lighting/scene_json.hpp"
#include "lighting/study.hpp"
#include "lighting/vtk_scene.hpp"
#include "meshio/atomic_file.hpp"
#include "meshio/generators.hpp"
#include "meshio/normal_error.hpp"
#include "meshio/normals.hpp"
#include "meshio/write.hpp"

using namespace meshlit;
namespace fs = std::filesystem;

namespace {

using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point t) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t).count();
}

class Progress {
 public:
  explicit Progress(int total) : total_(total) {}
  void step(const std::string& what) {
    ++done_;
    const int width = 30, filled = total_ ? done_ * width / total_ : width;
    std::fprintf(stderr, "\r[%s%s] %3d%% %-40.40s", std::string(std::size_t(filled), '#').c_str(),
                 std::string(std::size_t(width - filled), '.').c_str(),
                 total_ ? 100 * done_ / total_ : 100, what.c_str());
    if (done_ >= total_) std::fprintf(stderr, "\n");
  }

 private:
  int total_, done_ = 0;
};

// ---- images

// VTK's own pipeline for the same mesh and view: vtkPolyDataNormals and the stock mapper with
// VTK's lighting (a headlight), timed the same way.
StudyImage render_stock(const LoadedMesh& mesh, const Scene& s, int frames) {
  OffscreenContext context(s.width, s.height);
  vtkGenericOpenGLRenderWindow* window = context.window();
  window->SetMultiSamples(0);
  vtkNew<vtkRenderer> renderer;
  window->AddRenderer(renderer);
  const FaceTable t = face_table(mesh.mesh);
  vtkNew<vtkPoints> pts;
  for (const Vec3d& p : t.points) pts->InsertNextPoint(p[0], p[1], p[2]);
  vtkNew<vtkCellArray> polys;
  for (std::size_t f = 0; f < t.face_count(); ++f) {
    std::vector<vtkIdType> ids(t.corner_vertex.begin() + t.face_start[f],
                               t.corner_vertex.begin() + t.face_start[f + 1]);
    polys->InsertNextCell(vtkIdType(ids.size()), ids.data());
  }
  vtkNew<vtkPolyData> pd;
  pd->SetPoints(pts);
  pd->SetPolys(polys);
  vtkNew<vtkPolyDataNormals> normals;
  normals->SetInputData(pd);
  normals->SplittingOff();
  normals->ConsistencyOff();
  vtkNew<vtkPolyDataMapper> mapper;
  mapper->SetInputConnection(normals->GetOutputPort());
  vtkNew<vtkActor> actor;
  actor->SetMapper(mapper);
  renderer->AddActor(actor);
  vtkCamera* cam = renderer->GetActiveCamera();
  cam->SetPosition(&(*s.camera.position)[0]);
  cam->SetFocalPoint(&(*s.camera.focal_point)[0]);
  cam->SetViewUp(&(*s.camera.view_up)[0]);
  cam->SetClippingRange((*s.camera.clipping_range)[0], (*s.camera.clipping_range)[1]);
  StudyImage r;
  const FrameTiming timing = time_frames(window, renderer, frames);
  r.frame_ms = timing.frame_ms;
  r.build_ms = std::max(0.0, timing.first_ms - timing.frame_ms);
  return r;
}

StudyImage render_offscreen(const LoadedMesh& mesh, const Scene& s, int samples,
                            StudyPipeline pipeline, int frames) {
  if (pipeline == StudyPipeline::stock) return render_stock(mesh, s, frames);
  const bool cpu = pipeline == StudyPipeline::cpu;
  OffscreenContext context(s.width, s.height);
  vtkGenericOpenGLRenderWindow* window = context.window();
  window->SetMultiSamples(samples);
  SceneView view;
  window->AddRenderer(view.renderer());
  view.set_cpu_lighting(cpu);
  const Material m = resolve(Material{}, s.material);
  view.set_mesh(mesh, s);
  view.set_scene(s, m, m, true);
  StudyImage r;
  const FrameTiming t = time_frames(window, view.renderer(), frames);
  r.frame_ms = t.frame_ms;
  r.build_ms = std::max(0.0, t.first_ms - t.frame_ms);
  r.rgb = read_rgb(window);
  return r;
}

// Mean and 99th percentile of the channel error, in 8-bit units, over pixels fully inside the
// exact silhouette (coverage 1) that the render covers too.
void heat_map(const std::string& path, const std::vector<double>& err, int w, int h) {
  vtkNew<vtkImageData> im;
  im->SetDimensions(w, h, 1);
  im->AllocateScalars(VTK_UNSIGNED_CHAR, 3);
  auto* p = static_cast<unsigned char*>(im->GetScalarPointer());
  for (std::size_t i = 0; i < err.size(); ++i) {
    // Black: outside; blue (0) .. green .. red (16/255 or more) inside.
    const double t = err[i] < 0 ? -1 : std::min(1.0, err[i] / 16);
    const unsigned char c[3] = {
        static_cast<unsigned char>(t < 0 ? 0 : 255 * std::min(1.0, 2 * t)),
        static_cast<unsigned char>(t < 0 ? 0 : 255 * (1 - std::abs(2 * t - 1))),
        static_cast<unsigned char>(t < 0 ? 0 : 255 * std::max(0.0, 1 - 2 * t))};
    std::copy(c, c + 3, p + 3 * i);
  }
  write_image(im, path);  // whole or not at all, every write checked
}

// ---- plot: error against time, with the Pareto front (no choice both faster and more exact)

void plot(const std::string& path, const std::string& title, const std::vector<StudyRow>& rows,
          const std::string& metric) {
  std::vector<std::pair<double, double>> pts;  // ms, error
  for (const StudyRow& r : rows)
    if (r.metric == metric && r.ms > 0) pts.push_back({r.ms, std::max(r.value, 1e-6)});
  if (pts.empty()) return;
  std::sort(pts.begin(), pts.end());
  std::vector<std::pair<double, double>> front;
  double best = 1e300;
  for (const auto& p : pts)
    if (p.second < best) {
      best = p.second;
      front.push_back(p);
    }
  OffscreenContext context(640, 480);
  vtkNew<vtkContextView> view;
  view->SetRenderWindow(context.window());
  vtkNew<vtkChartXY> chart;
  view->GetScene()->AddItem(chart);
  chart->SetTitle(title.c_str());
  auto table = [](const std::vector<std::pair<double, double>>& v) {
    vtkNew<vtkTable> t;
    vtkNew<vtkFloatArray> x, y;
    x->SetName("time (ms)");
    y->SetName("error");
    for (const auto& [a, b] : v) {
      x->InsertNextValue(float(a));
      y->InsertNextValue(float(b));
    }
    t->AddColumn(x);
    t->AddColumn(y);
    return vtkSmartPointer<vtkTable>(t.Get());
  };
  const auto all = table(pts), pf = table(front);
  vtkPlot* p = chart->AddPlot(vtkChart::POINTS);
  p->SetInputData(all, 0, 1);
  vtkPlot* l = chart->AddPlot(vtkChart::LINE);
  l->SetInputData(pf, 0, 1);
  l->SetColor(220, 40, 40, 255);
  l->SetWidth(2);
  chart->GetAxis(vtkAxis::BOTTOM)->SetTitle("time (ms)");
  chart->GetAxis(vtkAxis::LEFT)->SetTitle(metric.c_str());
  chart->GetAxis(vtkAxis::BOTTOM)->SetLogScale(true);
  chart->GetAxis(vtkAxis::LEFT)->SetLogScale(true);
  view->GetRenderer()->SetBackground(1, 1, 1);
  context.window()->SetMultiSamples(0);
  view->GetRenderWindow()->Render();
  view->GetRenderWindow()
      ->Render();  // the first frame lays the chart out, the second draws the plots in it
  write_image(view->GetRenderWindow(), path);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "Measures every accuracy choice for error and for time on the same work, and writes a CSV,\n"
      "PNG plots and the report. --quick runs a small version (CI).",
      "meshlit-study"};
  bool quick = false;
  std::string out = "study", report;
  app.add_flag("--quick", quick, "fewer resolutions and smaller images (under a minute)");
  app.add_option("--out", out, "folder for study.csv and the PNGs")->capture_default_str();
  app.add_option("--report", report, "write the Markdown report here (e.g. docs/accuracy.md)");
  return tool_main(app, argc, argv, [&] {
    const auto start = Clock::now();
    std::error_code ec;
    fs::create_directories(out, ec);
    if (ec) throw OutputError(out, "cannot create the folder: " + ec.message());
    check_output(out + "/study.csv");
    if (!report.empty()) check_output(report);
    std::vector<StudyRow> rows;
    Progress progress(study_steps(quick));
    StudyOptions options;
    options.quick = quick;
    options.progress = [&](const std::string& what) { progress.step(what); };
    study_normals(options, rows);
    std::vector<HeatMap> heat;
    study_images(
        options,
        [&](const LoadedMesh& m, const Scene& sc, int samples, StudyPipeline cpu) {
          return render_offscreen(m, sc, samples, cpu, quick ? 2 : 5);
        },
        rows, heat);
    for (const HeatMap& h : heat)
      heat_map(out + "/heat-" + h.name + ".png", h.error, h.width, h.height);
    {
      std::ostringstream csv;
      csv << "study,choice,subject,faces,metric,value,ms\n";
      char v[64], t[64];
      for (const StudyRow& r : rows) {
        std::snprintf(v, sizeof v, "%.6g", r.value);
        std::snprintf(t, sizeof t, "%.6g", r.ms);
        csv << r.study << "," << r.choice << "," << r.subject << "," << r.resolution << ","
            << r.metric << "," << v << "," << t << "\n";
      }
      write_file_atomically(out + "/study.csv", csv.str());
    }
    std::vector<StudyRow> normals_torus, image_hl;
    for (const StudyRow& r : rows) {
      if (r.study == "normals" && r.subject == "torus irregular") normals_torus.push_back(r);
      if (r.study == "image tight highlight") image_hl.push_back(r);
    }
    plot(out + "/pareto-normals.png",
         "vertex normals, irregular torus: mean error (deg) against time", normals_torus,
         "mean_deg");
    plot(out + "/pareto-images.png",
         "images, tight highlight: mean error (8-bit) against frame time", image_hl, "mean_err");
    const double total_s = ms_since(start) / 1000;
    if (!report.empty()) {
      const std::string command = std::string("meshlit-study") + (quick ? " --quick" : "") +
                                  " --out " + out + " --report " + report;
      const std::string figures =
          fs::relative(out, fs::path(report).parent_path().empty() ? fs::path(".")
                                                                   : fs::path(report).parent_path())
              .string();
      write_file_atomically(report, study_report(rows, command, total_s, figures));
    }
    std::printf("meshlit-study: %zu measurements in %.1f s; %s/study.csv%s\n", rows.size(), total_s,
                out.c_str(), report.empty() ? "" : (", " + report).c_str());
    return int(kExitOk);
  });
}
