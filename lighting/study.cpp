#include "lighting/study.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <optional>

#include <vtkCellArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataNormals.h>

#include "lighting/exact.hpp"
#include "lighting/scene_json.hpp"
#include "meshio/generators.hpp"
#include "meshio/normal_error.hpp"
#include "meshio/normals.hpp"
#include "meshio/write.hpp"

namespace meshlit {

const ImageScene kStudyScenes[3] = {

    {"tight highlight",
     R"({"lights": [{"position": [1, 1, 2, 0]}], "global_ambient": [0.1, 0.1, 0.1, 1],
       "material": {"diffuse": [0.6, 0.3, 0.2, 1], "specular": [1, 1, 1, 1], "shininess": 200}})"},
    {"spotlight edge",
     R"({"lights": [{"position": [0, 0, 4, 1], "spot": {"direction": [0.15, 0.1, -1], "cutoff": 12, "exponent": 2}}],
       "global_ambient": [0.05, 0.05, 0.05, 1], "material": {"diffuse": [0.8, 0.8, 0.8, 1]}})"},
    {"near light",
     R"({"lights": [{"position": [0.4, 0.5, 1.25, 1], "attenuation": [0, 0, 1]}], "global_ambient": [0, 0, 0, 1],
       "material": {"diffuse": [0.5, 0.5, 0.5, 1], "specular": [0.5, 0.5, 0.5, 1], "shininess": 20}})"},
};

namespace {

using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point t) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t).count();
}

template <class F>
double median_ms(int runs, F&& f) {
  std::vector<double> t;
  for (int i = 0; i < runs; ++i) {
    const auto t0 = Clock::now();
    f();
    t.push_back(ms_since(t0));
  }
  std::sort(t.begin(), t.end());
  return t[t.size() / 2];
}

// Every image of the study: the unit sphere at the origin seen from (0, 0, 4.2) through a 30 degree
// view, the scene's camera and the exact reference's the same.
const PinholeCamera kStudyCamera{{0, 0, 4.2}, {0, 0, 0}, {0, 1, 0}, 30};

void look_at_unit_sphere(Scene& s, int w, int h) {
  s.width = w;
  s.height = h;
  s.camera.position = kStudyCamera.position;
  s.camera.focal_point = kStudyCamera.focal_point;
  s.camera.view_up = kStudyCamera.view_up;
  s.camera.view_angle_degrees = kStudyCamera.view_angle_degrees;
  s.camera.clipping_range = std::array<double, 2>{1, 10};
}

ExactImage exact_unit_sphere(const Scene& s) {
  return exact_sphere_image(s, kStudyCamera, {0, 0, 0}, 1, s.width, s.height);
}

}  // namespace

int study_steps(bool quick) {
  const int robustness = 8;  // hard_cases()
  return (quick ? 4 * 2 * 2 + 3 * 2 + 3 : 4 * 2 * 5 + 3 * 5 + 3) + robustness;
}

void study_normals(const StudyOptions& o, std::vector<StudyRow>& rows) {
  const bool quick = o.quick;
  const std::vector<Surface> surfaces = {Surface::sphere, Surface::ellipsoid, Surface::torus,
                                         Surface::uvsphere};
  for (Surface s : surfaces)
    for (bool irregular : {false, true}) {
      const std::vector<int> res =
          (s == Surface::sphere || s == Surface::ellipsoid)
              ? (quick ? std::vector<int>{2, 4} : std::vector<int>{2, 3, 4, 5, 6})
              : (quick ? std::vector<int>{16, 48} : std::vector<int>{16, 32, 64, 128, 256});
      for (int r : res) {
        ExactSurface e = make_surface({s, r, irregular, 7});
        const std::string subject =
            std::string(to_string(s)) + (irregular ? " irregular" : " regular");
        const double faces = double(e.mesh.n_faces());
        const FaceTable t = face_table(e.mesh, true);
        const int runs = quick ? 1 : 3;
        for (FaceNormalMethod fm : {FaceNormalMethod::newell, FaceNormalMethod::cross})
          for (VertexWeighting w : {VertexWeighting::uniform, VertexWeighting::area,
                                    VertexWeighting::angle, VertexWeighting::max})
            for (bool single : {false, true})
              for (double crease : {180.0, 60.0}) {
                if (crease < 180 && (single || fm == FaceNormalMethod::cross)) continue;
                const NormalOptions o{fm, w, crease, 1};
                std::string choice = std::string(to_string(fm)) + "+" + to_string(w) + "+" +
                                     (single ? "float" : "double") +
                                     (crease < 180 ? "+crease60" : "");
                AngleStats a;
                double ms = 0;
                if (single) {
                  Normals<float> n;
                  ms = median_ms(runs, [&] { compute_normals(t, o, n); });
                  std::vector<Vec3f> v(n.vertex.begin(), n.vertex.begin() + long(e.normals.size()));
                  a = angle_error(v, e.normals);
                } else {
                  Normals<double> n;
                  ms = median_ms(runs, [&] { compute_normals(t, o, n); });
                  std::vector<Vec3d> v(e.normals.size());
                  // With creases a vertex may have several normals: its first fan's stands for it.
                  for (std::size_t i = 0; i < v.size(); ++i) v[i] = n.vertex[i];
                  a = angle_error(v, e.normals);
                }
                rows.push_back({"normals", choice, subject, faces, "mean_deg", a.mean_degrees, ms});
                rows.push_back({"normals", choice, subject, faces, "p95_deg", a.p95_degrees, ms});
                rows.push_back({"normals", choice, subject, faces, "max_deg", a.max_degrees, ms});
              }
        // Peers on the same mesh.
        {
          Mesh copy = e.mesh;
          copy.request_face_normals();
          copy.request_vertex_normals();
          const double ms = median_ms(runs, [&] { copy.update_normals(); });
          std::vector<Vec3d> v(e.normals.size());
          for (std::size_t i = 0; i < v.size(); ++i) v[i] = copy.normal(Mesh::VertexHandle(int(i)));
          const AngleStats a = angle_error(v, e.normals);
          rows.push_back({"normals", "peer:OpenMesh update_normals", subject, faces, "mean_deg",
                          a.mean_degrees, ms});
          rows.push_back({"normals", "peer:OpenMesh update_normals", subject, faces, "max_deg",
                          a.max_degrees, ms});
        }
        // Peer: vtkPolyDataNormals (splitting and consistency off) on the same triangles.
        {
          vtkNew<vtkPoints> pts;
          pts->SetDataTypeToDouble();
          for (const Vec3d& p : t.points) pts->InsertNextPoint(p[0], p[1], p[2]);
          vtkNew<vtkCellArray> tris;
          for (std::size_t f = 0; f < t.face_count(); ++f) {
            const vtkIdType ids[3] = {t.corner_vertex[t.face_start[f]],
                                      t.corner_vertex[t.face_start[f] + 1],
                                      t.corner_vertex[t.face_start[f] + 2]};
            tris->InsertNextCell(3, ids);
          }
          vtkNew<vtkPolyData> pd;
          pd->SetPoints(pts);
          pd->SetPolys(tris);
          vtkNew<vtkPolyDataNormals> filter;
          filter->SetInputData(pd);
          filter->SplittingOff();
          filter->ConsistencyOff();
          filter->AutoOrientNormalsOff();
          const double ms = median_ms(runs, [&] {
            filter->Modified();
            filter->Update();
          });
          vtkDataArray* a = filter->GetOutput()->GetPointData()->GetNormals();
          std::vector<Vec3d> v(e.normals.size());
          for (std::size_t i = 0; i < v.size(); ++i) a->GetTuple(vtkIdType(i), &v[i][0]);
          const AngleStats s2 = angle_error(v, e.normals);
          rows.push_back({"normals", "peer:vtkPolyDataNormals", subject, faces, "mean_deg",
                          s2.mean_degrees, ms});
          rows.push_back({"normals", "peer:vtkPolyDataNormals", subject, faces, "max_deg",
                          s2.max_degrees, ms});
        }
        if (o.progress) o.progress("normals " + subject + " " + std::to_string(int(faces)));
      }
    }
}

std::pair<double, double> image_error(const std::vector<unsigned char>& rgb, const ExactImage& e,
                                      std::vector<double>* per_pixel) {
  std::vector<double> err;
  if (per_pixel) per_pixel->assign(e.colour.size(), -1);
  for (std::size_t i = 0; i < e.colour.size(); ++i) {
    if (e.coverage[i] < 1) continue;
    double worst = 0;
    for (int k = 0; k < 3; ++k)
      worst = std::max(worst, std::abs(rgb[3 * i + std::size_t(k)] - 255 * e.colour[i][k]));
    err.push_back(worst);
    if (per_pixel) (*per_pixel)[i] = worst;
  }
  if (err.empty()) return {0, 0};
  double sum = 0;
  for (double x : err) sum += x;
  std::sort(err.begin(), err.end());
  return {sum / double(err.size()),
          err[std::min(err.size() - 1, std::size_t(0.99 * double(err.size())))]};
}

void study_images(const StudyOptions& o, const StudyRenderer& render, std::vector<StudyRow>& rows,
                  std::vector<HeatMap>& heat) {
  const bool quick = o.quick;
  const int w = quick ? 160 : 320, h = quick ? 120 : 240;
  const std::vector<int> levels = quick ? std::vector<int>{2, 4} : std::vector<int>{1, 2, 3, 4, 5};
  for (const ImageScene& is : kStudyScenes) {
    Scene s = parse_scene(is.json, is.name);
    look_at_unit_sphere(s, w, h);
    const ExactImage exact = exact_unit_sphere(s);
    for (int level : levels) {
      ExactSurface e = make_surface({Surface::sphere, level, false, 1});
      const LoadedMesh mesh = as_loaded(std::move(e.mesh), "sphere");
      const double faces = double(mesh.mesh.n_faces());
      struct Choice {
        std::string name;
        Shading shading;
        Highlight highlight;
        bool cpu;
      };
      const std::vector<Choice> choices = {
          {"flat", Shading::flat, Highlight::blinn, false},
          {"gouraud", Shading::gouraud, Highlight::blinn, false},
          {"phong", Shading::phong, Highlight::blinn, false},
          {"phong+phong highlight", Shading::phong, Highlight::phong, false},
          {"gouraud (lighting cpu)", Shading::gouraud, Highlight::blinn, true}};
      for (const Choice& c : choices) {
        Scene sc = s;
        sc.shading = c.shading;
        sc.specular = c.highlight;
        const StudyImage r =
            render(mesh, sc, 0, c.cpu ? StudyPipeline::cpu : StudyPipeline::shader);
        // The Phong highlight model has its own exact image.
        const std::optional<ExactImage> own = c.highlight == Highlight::phong
                                                  ? std::optional<ExactImage>(exact_unit_sphere(sc))
                                                  : std::nullopt;
        std::vector<double> per_pixel;
        const auto [mean, p99] = image_error(r.rgb, own ? *own : exact, &per_pixel);
        rows.push_back({"image " + std::string(is.name), c.name, "sphere", faces, "mean_err", mean,
                        r.frame_ms});
        rows.push_back(
            {"image " + std::string(is.name), c.name, "sphere", faces, "p99_err", p99, r.frame_ms});
        rows.push_back({"image " + std::string(is.name), c.name, "sphere", faces, "shader_build",
                        r.build_ms, r.build_ms});
        if (level == levels[levels.size() / 2] && (c.name == "flat" || c.name == "gouraud")) {
          std::string file = is.name;
          std::replace(file.begin(), file.end(), ' ', '-');
          heat.push_back({file + "-" + c.name, per_pixel, w, h});
        }
      }
      {  // the peer: VTK's stock mapper, its own Gouraud lighting, on the same mesh and view
        Scene sc = s;
        sc.shading = Shading::gouraud;
        const StudyImage r = render(mesh, sc, 0, StudyPipeline::stock);
        rows.push_back({"image " + std::string(is.name), "peer:VTK stock mapper (gouraud)",
                        "sphere", faces, "frame", 0, r.frame_ms});
      }
      if (o.progress)
        o.progress(std::string("images ") + is.name + " level " + std::to_string(level));
    }
  }
  // Multisampling: silhouette pixels against the exact coverage, on a white emissive sphere.
  Scene s = parse_scene(
      R"({"lights": [], "global_ambient": [0, 0, 0, 1], "material": {"emissive": [1, 1, 1, 1], "diffuse": [0, 0, 0, 1], "ambient": [0, 0, 0, 1]}})",
      "coverage");
  look_at_unit_sphere(s, w, h);
  const ExactImage exact = exact_unit_sphere(s);
  ExactSurface e = make_surface({Surface::sphere, quick ? 4 : 6, false, 1});
  const LoadedMesh mesh = as_loaded(std::move(e.mesh), "sphere");
  for (int samples : {0, 2, 4}) {
    const StudyImage r = render(mesh, s, samples, StudyPipeline::shader);
    double sum = 0;
    std::size_t n = 0;
    for (std::size_t i = 0; i < exact.coverage.size(); ++i) {
      if (exact.coverage[i] <= 0 || exact.coverage[i] >= 1) continue;
      sum += std::abs(r.rgb[3 * i] - 255 * exact.coverage[i]);
      ++n;
    }
    rows.push_back({"multisampling", std::to_string(samples) + " samples", "sphere silhouette",
                    double(mesh.mesh.n_faces()), "mean_err", n ? sum / double(n) : 0, r.frame_ms});
    if (o.progress) o.progress("multisampling " + std::to_string(samples));
  }
}

}  // namespace meshlit
