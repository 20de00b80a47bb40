// meshlit-study: what each accuracy choice buys and costs, measured on the same work in one run.
// The measuring is lighting/study.hpp's; this command renders for it through OSMesa, shows the
// progress, and writes the CSV, the plots (VTK's charts offscreen), the heat maps and the report.

#include <algorithm>
#include <array>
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
#include <vtkChartLegend.h>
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

// ---- plots: error against time, one series per choice (its points are its resolutions), a
// legend keyed by colour and marker, and the Pareto front (no point both faster and more exact)

struct Series {
  std::string label;
  int marker = vtkPlotPoints::CIRCLE;
  std::array<unsigned char, 3> colour{0, 0, 0};
  std::vector<std::pair<double, double>> points;  // ms, error; coarse to fine
};

vtkSmartPointer<vtkTable> xy_table(const std::vector<std::pair<double, double>>& v,
                                   const std::string& y_name) {
  vtkNew<vtkTable> t;
  vtkNew<vtkFloatArray> x, y;
  x->SetName("time (ms)");
  y->SetName(y_name.c_str());  // the legend's label
  for (const auto& [a, b] : v) {
    x->InsertNextValue(float(a));
    y->InsertNextValue(float(b));
  }
  t->AddColumn(x);
  t->AddColumn(y);
  return vtkSmartPointer<vtkTable>(t.Get());
}

void plot(const std::string& path, const std::string& title, std::vector<Series> series,
          const std::string& y_title) {
  std::vector<std::pair<double, double>> all;
  // A series' line joins its resolutions coarse to fine (the rows' order), not by time: a
  // frame time can fall with more faces by the machine's noise.
  for (const Series& s : series) all.insert(all.end(), s.points.begin(), s.points.end());
  if (all.empty()) return;
  const auto front = pareto_front(all);
  OffscreenContext context(1000, 640);
  vtkNew<vtkContextView> view;
  view->SetRenderWindow(context.window());
  vtkNew<vtkChartXY> chart;
  view->GetScene()->AddItem(chart);
  chart->SetTitle(title.c_str());
  chart->GetTitleProperties()->SetFontSize(15);
  // The front first, wide and pale, so that the markers on it stay readable.
  vtkPlot* l = chart->AddPlot(vtkChart::LINE);
  l->SetInputData(xy_table(front, "Pareto front (nothing faster is more exact)"), 0, 1);
  l->SetColor(255, 170, 170, 255);
  l->SetWidth(7);
  for (const Series& s : series) {
    if (s.points.empty()) continue;
    auto* p = vtkPlotLine::SafeDownCast(chart->AddPlot(vtkChart::LINE));
    p->SetInputData(xy_table(s.points, s.label), 0, 1);
    p->SetColor(s.colour[0], s.colour[1], s.colour[2], 255);
    p->SetWidth(1);
    p->SetMarkerStyle(s.marker);
    p->SetMarkerSize(9);
  }
  chart->SetShowLegend(true);
  chart->GetLegend()->SetInline(false);  // beside the plot: the points stay uncovered
  chart->GetLegend()->SetHorizontalAlignment(vtkChartLegend::RIGHT);
  chart->GetLegend()->SetVerticalAlignment(vtkChartLegend::TOP);
  chart->GetLegend()->SetLabelSize(11);
  chart->GetAxis(vtkAxis::BOTTOM)->SetTitle("time (ms)");
  chart->GetAxis(vtkAxis::LEFT)->SetTitle(y_title.c_str());
  chart->GetAxis(vtkAxis::BOTTOM)->SetLogScale(true);
  chart->GetAxis(vtkAxis::LEFT)->SetLogScale(true);
  view->GetRenderer()->SetBackground(1, 1, 1);
  context.window()->SetMultiSamples(0);
  view->GetRenderWindow()->Render();
  view->GetRenderWindow()
      ->Render();  // the first frame lays the chart out, the second draws the plots in it
  write_image(view->GetRenderWindow(), path);
}

// Colour by one part of the choice, marker by the rest, so that a family reads at a glance.
std::array<unsigned char, 3> colour_of(const std::string& key) {
  static const std::map<std::string, std::array<unsigned char, 3>> c = {
      {"uniform", {31, 119, 180}},   {"area", {255, 127, 14}},   {"angle", {44, 160, 44}},
      {"max", {148, 103, 189}},      {"flat", {31, 119, 180}},   {"gouraud", {255, 127, 14}},
      {"phong", {44, 160, 44}},      {"OpenMesh update_normals", {127, 127, 127}},
      {"vtkPolyDataNormals", {0, 0, 0}}, {"cpu", {140, 86, 75}}, {"phong highlight", {214, 39, 40}}};
  const auto it = c.find(key);
  return it == c.end() ? std::array<unsigned char, 3>{0, 0, 0} : it->second;
}

// One series a choice, its points the rows of `metric` (time, error); `describe` names it,
// colours and marks it from its columns.
template <class Describe>
std::vector<Series> series_by_choice(const std::vector<StudyRow>& rows, const std::string& metric,
                                     Describe describe) {
  std::map<std::string, Series> by;
  for (const StudyRow& r : rows) {
    if (r.metric != metric || !(r.ms > 0)) continue;
    Series& s = by[r.choice];
    if (s.label.empty()) describe(r, choice_columns(r.study, r.choice), s);
    s.points.push_back({r.ms, std::max(r.value, 1e-6)});
  }
  std::vector<Series> out;
  for (auto& [k, s] : by) out.push_back(std::move(s));
  return out;
}

std::vector<Series> normals_series(const std::vector<StudyRow>& rows, const std::string& metric) {
  return series_by_choice(rows, metric, [](const StudyRow& r, const ChoiceColumns& c, Series& s) {
    s.label = r.choice.rfind("peer:", 0) == 0 ? c.implementation : r.choice;
    s.colour = colour_of(c.weighting.empty() ? c.implementation : c.weighting);
    s.marker = c.implementation != "meshlit" ? vtkPlotPoints::DIAMOND
               : c.crease != "off"          ? vtkPlotPoints::DIAMOND
               : c.face == "cross"          ? (c.precision == "float" ? vtkPlotPoints::CROSS
                                                                      : vtkPlotPoints::SQUARE)
               : c.precision == "float"     ? vtkPlotPoints::PLUS
                                            : vtkPlotPoints::CIRCLE;
  });
}

std::vector<Series> image_series(const std::vector<StudyRow>& rows, const std::string& metric) {
  return series_by_choice(rows, metric, [](const StudyRow&, const ChoiceColumns& c, Series& s) {
    s.label = c.shading + " shading, " + c.highlight + " highlight" +
              (c.implementation == "meshlit" ? "" : ", lighting on the cpu");
    s.colour = colour_of(c.implementation != "meshlit" ? "cpu"
                         : c.highlight == "phong"      ? "phong highlight"
                                                       : c.shading);
    s.marker = c.shading == "flat"      ? vtkPlotPoints::SQUARE
               : c.shading == "gouraud" ? (c.implementation == "meshlit" ? vtkPlotPoints::CIRCLE
                                                                         : vtkPlotPoints::PLUS)
               : c.highlight == "phong" ? vtkPlotPoints::CROSS
                                        : vtkPlotPoints::DIAMOND;
  });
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
    study_robustness(options, rows);
    std::vector<HeatMap> heat;
    study_images(
        options,
        [&](const LoadedMesh& m, const Scene& sc, int samples, StudyPipeline cpu) {
          return render_offscreen(m, sc, samples, cpu, quick ? 2 : 5);
        },
        rows, heat);
    for (const HeatMap& h : heat)
      heat_map(out + "/heat-" + h.name + ".png", h.error, h.width, h.height);
    write_file_atomically(out + "/study.csv", study_csv(rows));
    std::vector<StudyRow> normals_torus, image_hl;
    for (const StudyRow& r : rows) {
      if (r.study == "normals" && r.subject == "torus irregular") normals_torus.push_back(r);
      if (r.study == "image tight highlight") image_hl.push_back(r);
    }
    plot(out + "/pareto-normals.png",
         "Vertex normals of the irregular torus: mean error against time\n(each choice's points "
         "are its resolutions, coarse to fine)",
         normals_series(normals_torus, "mean_deg"), "mean error (degrees)");
    plot(out + "/pareto-images.png",
         "Images of the tight highlight: mean error against frame time\n(each choice's points "
         "are its resolutions, coarse to fine)",
         image_series(image_hl, "mean_err"), "mean error (8-bit units, largest channel)");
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
