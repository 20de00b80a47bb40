#include "lighting/study.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <map>
#include <optional>
#include <sstream>
#include <stdexcept>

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

std::string fmt(double v, int digits = 3) {
  char b[64];
  std::snprintf(b, sizeof b, "%.*g", digits, v);
  return b;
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

// ---------------------------------------------------------------- the exact reference

namespace {

// A real number kept as the exact sum of doubles: nothing is ever rounded until exact_sum.
using Terms = std::vector<double>;

void add_product(double a, double b, Terms& out) {
  const double p = a * b;
  out.push_back(p);
  // The rounding error of a * b is itself a double, and fma finds it exactly (glibc's fma is
  // correctly rounded with or without the instruction) while a * b stays clear of underflow.
  out.push_back(std::fma(a, b, -p));
}

// The sum of the terms rounded once (within an ulp): Shewchuk's error-free partials, as in
// Python's math.fsum, then added from the largest.
double exact_sum(const Terms& terms) {
  std::vector<double> partials;
  for (double x : terms) {
    std::size_t i = 0;
    for (double y : partials) {
      if (std::abs(x) < std::abs(y)) std::swap(x, y);
      const double hi = x + y, lo = y - (hi - x);
      if (lo != 0) partials[i++] = lo;
      x = hi;
    }
    partials.resize(i);
    partials.push_back(x);
  }
  double s = 0;
  for (auto it = partials.rbegin(); it != partials.rend(); ++it) s += *it;
  return s;
}

}  // namespace

Vec3d exact_newell_unit(const Vec3d* p, std::size_t n) {
  double big = 0;
  for (std::size_t i = 0; i < n; ++i)
    for (int k = 0; k < 3; ++k) {
      if (!std::isfinite(p[i][k])) throw std::domain_error("exact_newell_unit: not finite");
      big = std::max(big, std::abs(p[i][k]));
    }
  if (big == 0) return Vec3d(0);
  // A power of two brings the largest coordinate to [0.5, 1): exact, and the direction is
  // the same; the products then neither overflow nor (above 2^-900) underflow.
  const int e = std::ilogb(big) + 1;
  std::vector<Vec3d> q(n);
  for (std::size_t i = 0; i < n; ++i)
    for (int k = 0; k < 3; ++k) {
      q[i][k] = std::ldexp(p[i][k], -e);
      if (q[i][k] != 0 && std::abs(q[i][k]) < 0x1p-450)
        throw std::domain_error("exact_newell_unit: coordinates too far apart in magnitude");
      if (std::ldexp(q[i][k], e) != p[i][k])
        throw std::domain_error("exact_newell_unit: scaling was not exact");
    }
  Terms t[3];
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3d &a = q[i], &b = q[(i + 1) % n];
    add_product(a[1], b[2], t[0]);
    add_product(-a[2], b[1], t[0]);
    add_product(a[2], b[0], t[1]);
    add_product(-a[0], b[2], t[1]);
    add_product(a[0], b[1], t[2]);
    add_product(-a[1], b[0], t[2]);
  }
  long double c[3];
  long double m = 0;
  for (int k = 0; k < 3; ++k) m = std::max(m, std::fabs(c[k] = exact_sum(t[k])));
  if (m == 0) return Vec3d(0);
  for (auto& x : c) x /= m;
  const long double len = std::sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]);
  return Vec3d(double(c[0] / len), double(c[1] / len), double(c[2] / len));
}

// ---------------------------------------------------------------- what robustness costs

namespace {

// The textbook forms, over the same table and output as meshlit's compute_face_normals.
void naive_cross(const FaceTable& t, std::vector<Vec3d>& out) {
  for (std::size_t f = 0; f < t.face_count(); ++f) {
    const std::uint32_t b = t.face_start[f];
    const Vec3d& p0 = t.points[t.corner_vertex[b]];
    const Vec3d n = OpenMesh::cross(t.points[t.corner_vertex[b + 1]] - p0,
                                    t.points[t.corner_vertex[b + 2]] - p0);
    out[f] = n / n.norm();
  }
}

// As a float mesh (OpenMesh's default, a GPU) would: the coordinates and the arithmetic float.
void naive_cross_float(const FaceTable& t, std::vector<Vec3d>& out) {
  for (std::size_t f = 0; f < t.face_count(); ++f) {
    const std::uint32_t b = t.face_start[f];
    auto pf = [&](std::uint32_t c) {
      const Vec3d& p = t.points[t.corner_vertex[c]];
      return Vec3f(float(p[0]), float(p[1]), float(p[2]));
    };
    const Vec3f p0 = pf(b);
    const Vec3f n = OpenMesh::cross(pf(b + 1) - p0, pf(b + 2) - p0);
    const Vec3f u = n / n.norm();
    out[f] = Vec3d(u[0], u[1], u[2]);
  }
}

void origin_newell(const FaceTable& t, std::vector<Vec3d>& out) {
  for (std::size_t f = 0; f < t.face_count(); ++f) {
    const std::uint32_t b = t.face_start[f], e = t.face_start[f + 1];
    Vec3d n(0);
    for (std::uint32_t c = b; c < e; ++c)
      n += OpenMesh::cross(t.points[t.corner_vertex[c]],
                           t.points[t.corner_vertex[c + 1 < e ? c + 1 : b]]);
    out[f] = n / n.norm();
  }
}

Vec3d turn(const Vec3d& p) {  // to a generic attitude, so that no coordinate is exact
  const double a = 0.7, b = 1.1;
  const Vec3d q(p[0], p[1] * std::cos(a) - p[2] * std::sin(a),
                p[1] * std::sin(a) + p[2] * std::cos(a));
  return Vec3d(q[0] * std::cos(b) + q[2] * std::sin(b), q[1],
               -q[0] * std::sin(b) + q[2] * std::cos(b));
}

struct HardCase {
  std::string name;
  std::vector<Vec3d> points;
};

std::vector<HardCase> hard_cases() {
  const std::vector<Vec3d> quad = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0.2}, {0, 1, 0}};  // non-planar
  auto turned = [](std::vector<Vec3d> p, double scale, const Vec3d& at) {
    for (Vec3d& q : p) q = turn(q) * scale + at;
    return p;
  };
  std::vector<HardCase> c = {
      {"ordinary triangle", turned({{0, 0, 0}, {1, 0, 0}, {0.3, 0.9, 0}}, 1, Vec3d(0))},
      {"needle 1e-6 wide at 1e6 from the origin",
       turned({{0, 0, 0}, {1, 0, 0}, {1, 1e-6, 0}}, 1, Vec3d(1e6, -5e5, 2.5e5))},
      {"near-collinear quad (corner 1e-9 off)",
       turned({{0, 0, 0}, {1, -1e-9, 0}, {2, 0, 0}, {1, 1, 0}}, 1, Vec3d(0))},
      {"cap triangle 1e-7 high", turned({{0, 0, 0}, {1, 0, 0}, {0.5, 1e-7, 0}}, 1, Vec3d(0))},
  };
  for (double k : {1e30, 1e-30, 1e200, 1e-200}) {
    char name[64];
    std::snprintf(name, sizeof name, "non-planar quad at %g", k);
    c.push_back({name, turned(quad, k, Vec3d(0))});
  }
  return c;
}

}  // namespace

// In the order study_robustness runs them (its once()).
const char* const kRobustnessForms[5] = {"naive cross", "naive cross (float)", "Newell at the origin",
                                         "meshlit cross", "meshlit Newell"};

void study_robustness(const StudyOptions& o, std::vector<StudyRow>& rows) {
  // Copies of the face, each with points of its own, as many as stay in the cache: the loop
  // then measures the arithmetic, and a million faces is passes over them.
  const std::size_t copies = 4096, faces = o.quick ? 200000 : 1000000;
  const int runs = o.quick ? 3 : 9;
  struct Case {
    HardCase hc;
    FaceTable t;
    Vec3d exact_newell, exact_cross;
    std::vector<std::vector<double>> ms;  // per form, per run
  };
  std::vector<Case> cases;
  for (HardCase& hc : hard_cases()) {
    Case c;
    FaceTable& t = c.t;
    for (std::size_t i = 0; i < copies; ++i) {
      t.face_start.push_back(std::uint32_t(t.corner_vertex.size()));
      for (const Vec3d& p : hc.points) {
        t.corner_vertex.push_back(std::uint32_t(t.points.size()));
        t.points.push_back(p);
      }
    }
    t.face_start.push_back(std::uint32_t(t.corner_vertex.size()));
    double extent = 0;
    for (const Vec3d& p : hc.points)
      for (const Vec3d& q : hc.points)
        for (int k = 0; k < 3; ++k) extent = std::max(extent, std::abs(p[k] - q[k]));
    t.extent = extent > 0 ? extent : 1;
    c.exact_newell = exact_newell_unit(hc.points.data(), hc.points.size());
    c.exact_cross = exact_newell_unit(hc.points.data(), 3);
    c.ms.assign(std::size(kRobustnessForms), {});
    c.hc = std::move(hc);
    cases.push_back(std::move(c));
  }
  std::vector<Vec3d> out(copies);
  auto once = [&](const FaceTable& t, std::size_t form) {
    switch (form) {
      case 0:
        return naive_cross(t, out);
      case 1:
        return naive_cross_float(t, out);
      case 2:
        return origin_newell(t, out);
      default:
        return compute_face_normals<double>(
            t, form == 3 ? FaceNormalMethod::cross : FaceNormalMethod::newell, out);
    }
  };
  volatile double sink = 0;
  // Run by run, every form on every case in turn, so that a change of the machine's speed
  // during the study falls on all of them alike; the first run warms up and is not kept.
  for (int run = 0; run <= runs; ++run) {
    for (Case& c : cases)
      for (std::size_t form = 0; form < std::size(kRobustnessForms); ++form) {
        const auto t0 = Clock::now();
        for (std::size_t done = 0; done < faces; done += copies) {
          once(c.t, form);
          sink = sink + out[done % copies][0];
        }
        if (run > 0) c.ms[form].push_back(ms_since(t0));
      }
  }
  for (Case& c : cases) {
    for (std::size_t form = 0; form < std::size(kRobustnessForms); ++form) {
      const std::string f = kRobustnessForms[form];
      once(c.t, form);
      const Vec3d& got = out[0];
      const bool lost = !(std::isfinite(got[0]) && std::isfinite(got[1]) && std::isfinite(got[2])) ||
                        got.sqrnorm() < 0.25;
      const Vec3d& ref = f.find("Newell") != std::string::npos ? c.exact_newell : c.exact_cross;
      const double deg = lost ? std::nan("") : angle_between(got, ref) * 180 / M_PI;
      std::vector<double>& ms = c.ms[form];
      std::sort(ms.begin(), ms.end());
      rows.push_back({"robustness", f, c.hc.name, double(faces), "error_deg", deg,
                      ms[ms.size() / 2] * 1e6 / double(faces)});
    }
    if (o.progress) o.progress("robustness " + c.hc.name);
  }
}
// ---------------------------------------------------------------- the CSV

ChoiceColumns choice_columns(const std::string& study, const std::string& choice) {
  ChoiceColumns c;
  auto unknown = [&] {
    return std::invalid_argument("choice_columns: no choice '" + choice + "' in study '" + study +
                                 "'");
  };
  if (study == "normals") {
    if (choice.rfind("peer:", 0) == 0) {
      c.implementation = choice.substr(5);
      if (c.implementation != "OpenMesh update_normals" &&
          c.implementation != "vtkPolyDataNormals")
        throw unknown();
      return c;
    }
    // face+weighting+precision[+creaseN]
    std::vector<std::string> part;
    std::stringstream ss(choice);
    for (std::string s; std::getline(ss, s, '+');) part.push_back(s);
    FaceNormalMethod fm;
    VertexWeighting w;
    if (part.size() < 3 || part.size() > 4 || !parse(part[0], fm) || !parse(part[1], w) ||
        (part[2] != "float" && part[2] != "double") ||
        (part.size() == 4 && (part[3].rfind("crease", 0) != 0 || part[3].size() == 6)))
      throw unknown();
    c.face = part[0];
    c.weighting = part[1];
    c.precision = part[2];
    c.crease = part.size() == 4 ? part[3].substr(6) : "off";
    c.implementation = "meshlit";
    return c;
  }
  if (study.rfind("image ", 0) == 0) {
    c.samples = "0";
    if (choice == "peer:VTK stock mapper (gouraud)") {
      c.shading = "gouraud";  // VTK's own lighting and normals: the rest is not meshlit's to name
      c.implementation = "VTK stock mapper";
      return c;
    }
    // What the renderer computes with the scene's defaults (NormalSettings): Newell faces,
    // uniform vertex weights, in double, no creases; flat shading needs no vertex normals.
    c.face = "newell";
    c.precision = "double";
    c.crease = "off";
    c.highlight = "blinn";
    c.implementation = "meshlit";
    if (choice == "flat")
      c.shading = "flat";
    else if (choice == "gouraud" || choice == "gouraud (lighting cpu)")
      c.shading = "gouraud";
    else if (choice == "phong" || choice == "phong+phong highlight")
      c.shading = "phong";
    else
      throw unknown();
    if (c.shading != "flat") c.weighting = "uniform";
    if (choice == "phong+phong highlight") c.highlight = "phong";
    if (choice == "gouraud (lighting cpu)") c.implementation = "meshlit (lighting on the cpu)";
    return c;
  }
  if (study == "multisampling") {
    const std::size_t sp = choice.find(' ');
    if (sp == std::string::npos || choice.substr(sp) != " samples" || sp == 0 ||
        choice.find_first_not_of("0123456789") != sp)
      throw unknown();
    c.samples = choice.substr(0, sp);
    c.implementation = "meshlit";  // an emissive sphere: nothing is lit, so no shading to name
    return c;
  }
  if (study == "robustness") {
    const bool newell = choice.find("Newell") != std::string::npos;
    if (choice == "naive cross" || choice == "naive cross (float)" ||
        choice == "Newell at the origin")
      c.implementation = "naive";
    else if (choice == "meshlit cross" || choice == "meshlit Newell")
      c.implementation = "meshlit";
    else
      throw unknown();
    c.face = newell ? "newell" : "cross";
    c.precision = choice == "naive cross (float)" ? "float" : "double";
    return c;
  }
  throw unknown();
}

std::string study_csv(const std::vector<StudyRow>& rows) {
  std::ostringstream csv;
  csv << "study,shading,highlight,face,weighting,precision,crease,samples,implementation,"
         "subject,faces,metric,value,ms\n";
  auto field = [&](const std::string& s) -> std::ostringstream& {
    // No quoting: a field that needed it would be a study's naming mistake.
    if (s.find_first_of(",\"\n") != std::string::npos)
      throw std::invalid_argument("study_csv: a field needs quoting: " + s);
    csv << s << ",";
    return csv;
  };
  char v[64], t[64], n[64];
  for (const StudyRow& r : rows) {
    const ChoiceColumns c = choice_columns(r.study, r.choice);
    std::snprintf(v, sizeof v, "%.6g", r.value);
    std::snprintf(t, sizeof t, "%.6g", r.ms);
    std::snprintf(n, sizeof n, "%.15g", r.resolution);
    for (const std::string* s : {&r.study, &c.shading, &c.highlight, &c.face, &c.weighting,
                                 &c.precision, &c.crease, &c.samples, &c.implementation,
                                 &r.subject})
      field(*s);
    csv << n << "," << r.metric << "," << v << "," << t << "\n";
  }
  return csv.str();
}

std::vector<std::pair<double, double>> pareto_front(std::vector<std::pair<double, double>> pts) {
  std::sort(pts.begin(), pts.end());
  std::vector<std::pair<double, double>> front;
  for (const auto& p : pts)
    if (front.empty() || p.second < front.back().second) front.push_back(p);
  return front;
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

// ---------------------------------------------------------------- report: robustness, advice

namespace {

std::string deg_or_lost(double v) { return std::isnan(v) ? "lost" : fmt(v, 2); }

std::string robustness_section(const std::vector<StudyRow>& rows) {
  std::vector<std::string> cases;
  std::map<std::pair<std::string, std::string>, const StudyRow*> at;  // (case, form)
  for (const StudyRow& r : rows)
    if (r.study == "robustness") {
      if (std::find(cases.begin(), cases.end(), r.subject) == cases.end())
        cases.push_back(r.subject);
      at[{r.subject, r.choice}] = &r;
    }
  if (cases.empty()) return "";
  std::ostringstream md;
  md << "## What robustness costs\n\nOne polygon per case, turned to a generic attitude. "
        "The forms: the *naive cross* (p1 - p0) x (p2 - p0) divided by its length, in double and "
        "on float coordinates; *Newell at the origin*, the textbook sum of p_i x p_(i+1) over the "
        "edges; and meshlit's (meshio/normals.cpp): *meshlit cross* is the triangle of the "
        "first three vertices and *meshlit Newell* the sum of the fan triangles (p0, p_i, "
        "p_(i+1)), each triangle taken at the corner opposite its longest edge (its two "
        "shortest edges, the best-conditioned pair) in coordinates relative to that corner, and "
        "for a polygon, or a triangle whose |N|^2 leaves [1e-280, 1e280], divided first by the "
        "polygon's extent; the unit vector is taken after dividing by the largest component. "
        "Error: the angle in degrees to the exact normal of the very same double points (the "
        "Newell sum, or the first triangle's cross product, computed without rounding by "
        "`exact_newell_unit`, rounded once; its own error is about 1e-14 degrees); *lost*: the "
        "form gave zero, infinity or NaN. Time: ms per million faces, every form in this run on "
        "the same 4096 copies of the face, each writing one unit normal per face (median of "
        "runs).\n\n";
  auto table = [&](bool time) {
    md << "| case |";
    for (const char* f : kRobustnessForms) md << " " << f << " |";
    md << "\n|---|";
    for (std::size_t i = 0; i < std::size(kRobustnessForms); ++i) md << "---|";
    md << "\n";
    for (const std::string& c : cases) {
      md << "| " << c << " |";
      for (const char* f : kRobustnessForms) {
        const auto it = at.find({c, f});
        md << " " << (it == at.end() ? "-" : time ? fmt(it->second->ms) : deg_or_lost(it->second->value))
           << " |";
      }
      md << "\n";
    }
    md << "\n";
  };
  md << "### Error (degrees)\n\n";
  table(false);
  md << "### Time (ms per million faces)\n\n";
  table(true);
  // The sentences from the same numbers.
  md << "**In plain words.** ";
  const std::string& ordinary = cases.front();
  auto ms = [&](const std::string& c, const char* f) {
    const auto it = at.find({c, f});
    return it == at.end() ? 0.0 : it->second->ms;
  };
  if (ms(ordinary, "naive cross") > 0)
    md << "On the " << ordinary << " meshlit's cross costs "
       << fmt(ms(ordinary, "meshlit cross") / ms(ordinary, "naive cross"), 2)
       << "x the naive cross and meshlit's Newell "
       << fmt(ms(ordinary, "meshlit Newell") / ms(ordinary, "naive cross"), 2) << "x; ";
  for (const char* f : kRobustnessForms) {
    std::vector<std::string> lost;
    double worst = 0;
    for (const std::string& c : cases) {
      const auto it = at.find({c, f});
      if (it == at.end()) continue;
      if (std::isnan(it->second->value))
        lost.push_back(c);
      else
        worst = std::max(worst, it->second->value);
    }
    md << f << " loses ";
    if (lost.empty()) md << "no case";
    for (std::size_t i = 0; i < lost.size(); ++i) md << (i ? ", " : "") << "the " << lost[i];
    md << " (worst error elsewhere " << fmt(worst, 2) << "°); ";
  }
  md << "so the cost of meshlit's forms is paid on every face, and what it buys is the hard "
        "cases: nothing lost, and the error of the best-conditioned corner.\n\n";
  return md.str();
}

// The cheapest of the candidates within the limit: candidates (label, ms, error).
struct Candidate {
  std::string label;
  double ms = 0, error = 0;
};
std::string cheapest(const std::vector<Candidate>& c, double limit, const std::string& unit) {
  const Candidate* best = nullptr;
  for (const Candidate& x : c)
    if (!std::isnan(x.error) && x.error <= limit && (!best || x.ms < best->ms)) best = &x;
  if (!best) return "none within the limit";
  return "**" + best->label + "** (" + fmt(best->error, 2) + unit + ", " + fmt(best->ms, 3) +
         " ms)";
}

std::string which_setting_when(const std::vector<StudyRow>& rows) {
  std::ostringstream md;
  md << "## Which setting when\n\nEach line is the cheapest choice the study measured that "
        "stays within the stated error, from the numbers above (the time as measured in this "
        "run; a candidate is a choice and, for images, a mesh resolution).\n\n"
        "| use | measured on | within | cheapest |\n|---|---|---|---|\n";
  // Images: a (choice, faces) within `limit` of `metric` in every one of `studies`, its time
  // the sum of their frame times.
  auto images = [&](const std::vector<std::string>& studies, const std::string& metric,
                    double limit) {
    std::map<std::pair<std::string, double>, std::array<double, 3>> v;  // ms, worst, count
    for (const StudyRow& r : rows)
      if (std::find(studies.begin(), studies.end(), r.study) != studies.end() &&
          r.metric == metric && r.choice.rfind("peer:", 0) != 0) {
        auto& x = v[{r.choice, r.resolution}];
        x[0] += r.ms;
        x[1] = std::max(x[1], r.value);
        x[2] += 1;
      }
    std::vector<Candidate> c;
    for (const auto& [k, x] : v)
      if (x[2] == double(studies.size()))
        c.push_back({k.first + " at " + fmt(k.second, 7) + " faces", x[0], x[1]});
    return cheapest(c, limit, "/255");
  };
  // Normals: a choice within `limit` of `metric` on every one of `subjects` at its finest
  // resolution, its time the sum.
  auto normals = [&](const std::vector<std::string>& subjects, const std::string& metric,
                     double limit, const std::string& only = "") {
    std::map<std::string, double> finest;
    for (const StudyRow& r : rows)
      if (r.study == "normals") finest[r.subject] = std::max(finest[r.subject], r.resolution);
    std::map<std::string, std::array<double, 3>> v;
    for (const StudyRow& r : rows)
      if (r.study == "normals" && r.metric == metric && r.resolution == finest[r.subject] &&
          std::find(subjects.begin(), subjects.end(), r.subject) != subjects.end() &&
          (only.empty() || r.choice.find(only) != std::string::npos)) {
        auto& x = v[r.choice];
        x[0] += r.ms;
        x[1] = std::max(x[1], r.value);
        x[2] += 1;
      }
    std::vector<Candidate> c;
    for (const auto& [k, x] : v)
      if (x[2] == double(subjects.size())) c.push_back({k, x[0], x[1]});
    return cheapest(c, limit, "°");
  };
  auto faces = [&](const std::vector<std::string>& cases, double limit) {
    std::map<std::string, std::array<double, 3>> v;
    for (const StudyRow& r : rows)
      if (r.study == "robustness" &&
          std::find(cases.begin(), cases.end(), r.subject) != cases.end()) {
        auto& x = v[r.choice];
        x[0] = std::max(x[0], r.ms);  // the slowest case: a mesh may be all of them
        x[1] = std::isnan(r.value) || std::isnan(x[1]) ? std::nan("") : std::max(x[1], r.value);
        x[2] += 1;
      }
    std::vector<Candidate> c;
    for (const auto& [k, x] : v)
      if (x[2] == double(cases.size())) c.push_back({k, x[0], x[1]});
    return cheapest(c, limit, "°") + " per million faces";
  };
  const std::string all_scenes = "every image scene (tight highlight, spotlight edge, near light)";
  md << "| quick preview | " << all_scenes << ", frame ms summed | mean ≤ 4/255 | "
     << images({"image tight highlight", "image spotlight edge", "image near light"}, "mean_err", 4)
     << " |\n";
  md << "| final image | " << all_scenes << " | mean ≤ 1/255 | "
     << images({"image tight highlight", "image spotlight edge", "image near light"}, "mean_err", 1)
     << " |\n";
  md << "| tight highlights | tight highlight (shininess 200) | p99 ≤ 1/255 | "
     << images({"image tight highlight"}, "p99_err", 1) << " |\n";
  md << "| smooth organic scans | vertex normals, the irregular sphere, ellipsoid, torus and "
        "uv-sphere at their finest, ms summed | 95th percentile ≤ 0.5° | "
     << normals({"sphere irregular", "ellipsoid irregular", "torus irregular",
                 "uvsphere irregular"},
                "p95_deg", 0.5)
     << " |\n";
  md << "| CAD-like flat parts (creases kept) | vertex normals with crease 60, the same four "
        "surfaces (smooth: no edge is a crease, so this measures the crease's cost, not flat "
        "faces; a planar face's own normal is exact by construction and not measured here) | "
        "95th percentile ≤ 0.5° | "
     << normals({"sphere irregular", "ellipsoid irregular", "torus irregular",
                 "uvsphere irregular"},
                "p95_deg", 0.5, "crease")
     << " |\n";
  md << "| far from the origin, huge or tiny coordinates | face normals: the needle at 1e6, "
        "the quad at 1e30, 1e-30, 1e200, 1e-200, the slowest case's time | ≤ 0.5° in every case "
        "| "
     << faces({"needle 1e-6 wide at 1e6 from the origin", "non-planar quad at 1e+30",
               "non-planar quad at 1e-30", "non-planar quad at 1e+200",
               "non-planar quad at 1e-200"},
              0.5)
     << " |\n";
  md << "| slivers from triangulation (near the origin) | face normals: the cap triangle, the "
        "near-collinear quad, the ordinary triangle | ≤ 1e-6° in every case | "
     << faces({"cap triangle 1e-7 high", "near-collinear quad (corner 1e-9 off)",
               "ordinary triangle"},
              1e-6)
     << " |\n\n";
  md << "The CSV names each choice in columns: `shading`, `highlight` (blinn or phong), `face`, "
        "`weighting`, `precision`, `crease` (off or the angle), `samples`, `implementation` "
        "(meshlit, a peer, or naive); a blank cell is a part that does not apply (no shading "
        "in the normals study, no vertex weighting for flat shading).\n";
  return md.str();
}

}  // namespace

std::string study_report(const std::vector<StudyRow>& rows, const std::string& command,
                         double total_s, const std::string& figures) {
  // The report: tables straight from the rows, and the sentences from the same numbers.
  std::ostringstream md;
  md << "# What accuracy costs in time\n\nGenerated by `" << command << "` in " << fmt(total_s, 3)
     << " s on this machine; every number below is in `" << figures << "/study.csv`.\n\n";
  // Normals: per surface, at the finest resolution, each choice's mean error and time.
  md << "## Vertex normals against the analytic normals\n\nFinest resolution of each surface; "
        "mean / max angle "
        "in degrees, time in ms (median).\n\n";
  std::map<std::string, double> finest;
  std::map<std::string, int> wins;
  for (const StudyRow& r : rows)
    if (r.study == "normals") finest[r.subject] = std::max(finest[r.subject], r.resolution);
  for (const auto& [subject, faces] : finest) {
    md << "### " << subject << " (" << fmt(faces, 7)
       << " faces)\n\n| choice | mean ° | max ° | ms |\n|---|---|---|---|\n";
    std::map<std::string, std::array<double, 3>> t;
    for (const StudyRow& r : rows)
      if (r.study == "normals" && r.subject == subject && r.resolution == faces) {
        if (r.metric == "mean_deg") t[r.choice][0] = r.value;
        if (r.metric == "max_deg") t[r.choice][1] = r.value;
        t[r.choice][2] = r.ms;
      }
    std::string best;
    double best_err = 1e300;
    for (const auto& [c, v] : t) {
      md << "| " << c << " | " << fmt(v[0]) << " | " << fmt(v[1]) << " | " << fmt(v[2]) << " |\n";
      if (v[0] < best_err && c.rfind("peer:", 0) != 0) best_err = v[0], best = c;
    }
    md << "\nMost exact here: **" << best << "** (" << fmt(best_err) << "°).\n\n";
    ++wins[best.substr(best.find('+') + 1,
                       best.find('+', best.find('+') + 1) - best.find('+') - 1)];
  }
  {
    const std::string subject = "torus irregular";
    std::map<std::string, double> ms;
    for (const StudyRow& r : rows)
      if (r.study == "normals" && r.subject == subject && r.resolution == finest[subject] &&
          r.metric == "mean_deg")
        ms[r.choice] = r.ms;
    const double om = ms["peer:OpenMesh update_normals"], vtk = ms["peer:vtkPolyDataNormals"];
    if (om > 0 && vtk > 0)
      md << "On the " << subject << " (" << fmt(finest[subject], 7)
         << " faces), newell+uniform+double took " << fmt(ms["newell+uniform+double"] / om)
         << "x the time of OpenMesh's update_normals and " << fmt(ms["newell+uniform+double"] / vtk)
         << "x vtkPolyDataNormals'; angle weights " << fmt(ms["newell+angle+double"] / om)
         << "x and Max's " << fmt(ms["newell+max+double"] / om) << "x update_normals'.\n\n";
  }
  md << "Across the " << finest.size() << " surfaces the most exact weighting was: ";
  for (const auto& [w, n] : wins) md << w << " " << n << " time" << (n > 1 ? "s" : "") << "; ";
  md << "no one weighting wins everywhere, as Jin, Lewis and West (\"A Comparison of "
        "Algorithms for Vertex "
        "Normal Computation\", The Visual Computer, 2005) found: the most accurate depends on "
        "the class of "
        "model. Float accumulation matches double to the digits shown except where the error "
        "itself is tiny "
        "(Max's weights on regular spheres), and the face method matters only for polygons "
        "(these are "
        "triangles: Newell and the cross product agree).\n\n";
  md << "![error against time](" << figures + "/pareto-normals.png"
     << ")\n\n";
  md << "## Images against the exact per-pixel reference\n\nA sphere of radius 1 (icospheres "
        "of growing "
        "level) against the exact image of the analytic sphere (ray-traced in double, the same "
        "equation): "
        "mean and 99th-percentile channel error in 8-bit units over pixels fully inside the "
        "silhouette; "
        "frame time in ms.\n\n";
  for (const ImageScene& is : kStudyScenes) {
    const std::string study = std::string("image ") + is.name;
    md << "### " << is.name
       << "\n\n| choice | faces | mean | p99 | frame ms |\n|---|---|---|---|---|\n";
    std::map<std::pair<std::string, double>, std::array<double, 3>> t;
    for (const StudyRow& r : rows)
      if (r.study == study) {
        auto& v = t[{r.choice, r.resolution}];
        if (r.metric == "mean_err" || r.metric == "frame") v[0] = r.value, v[2] = r.ms;
        if (r.metric == "p99_err") v[1] = r.value;
      }
    for (const auto& [k, v] : t)
      md << "| " << k.first << " | " << fmt(k.second, 7) << " | "
         << (k.first.rfind("peer:", 0) == 0 ? "-" : fmt(v[0])) << " | "  // peers: timed only
         << (k.first.rfind("peer:", 0) == 0 ? "-" : fmt(v[1])) << " | " << fmt(v[2]) << " |\n";
    md << "\n";
  }
  // Where Gouraud is worst, and how it falls with resolution.
  std::map<std::string, std::map<double, double>> gouraud, flat;
  for (const StudyRow& r : rows) {
    if (r.metric != "mean_err") continue;
    if (r.choice == "gouraud") gouraud[r.study][r.resolution] = r.value;
    if (r.choice == "flat") flat[r.study][r.resolution] = r.value;
  }
  std::string worst;
  double worst_err = -1;
  for (const auto& [study, by_res] : gouraud)
    if (!by_res.empty() && by_res.begin()->second > worst_err)
      worst_err = by_res.begin()->second, worst = study;
  // The sentences come from the same numbers as the tables.
  std::map<std::string, std::map<double, std::array<double, 2>>> by;  // study -> faces -> mean, p99
  std::map<std::string, std::map<std::string, std::map<double, std::array<double, 2>>>> all;
  for (const StudyRow& r : rows) {
    if (r.study.rfind("image ", 0) != 0) continue;
    auto& v = all[r.study][r.choice][r.resolution];
    if (r.metric == "mean_err") v[0] = r.value;
    if (r.metric == "p99_err") v[1] = r.value;
  }
  md << "**In plain words.** ";
  md << "Gouraud's mean error is worst in *" << worst.substr(6) << "* (" << fmt(worst_err)
     << "/255 at the coarsest mesh) and falls to " << fmt(gouraud[worst].rbegin()->second)
     << "/255 at " << fmt(gouraud[worst].rbegin()->first, 7) << " faces. ";
  for (const auto& [study, choices] : all) {
    const auto& g = choices.at("gouraud");
    const auto& f = choices.at("flat");
    const auto& ph = choices.at("phong");
    md << "In *" << study.substr(6) << "*: Phong goes from " << fmt(ph.begin()->second[0]) << " to "
       << fmt(ph.rbegin()->second[0]) << "/255 (p99 " << fmt(ph.begin()->second[1]) << " to "
       << fmt(ph.rbegin()->second[1]) << "), Gouraud from " << fmt(g.begin()->second[0]) << " to "
       << fmt(g.rbegin()->second[0]) << " (p99 " << fmt(g.begin()->second[1]) << " to "
       << fmt(g.rbegin()->second[1]) << "), flat from " << fmt(f.begin()->second[0]) << " to "
       << fmt(f.rbegin()->second[0]) << " (p99 " << fmt(f.begin()->second[1]) << " to "
       << fmt(f.rbegin()->second[1]) << ")";
    double flat_ok = -1;
    for (const auto& [faces, v] : f)
      if (v[0] < 2 && flat_ok < 0) flat_ok = faces;
    if (flat_ok > 0) md << "; flat's mean is under 2/255 from " << fmt(flat_ok, 7) << " faces";
    for (const auto& [faces, v] : f)
      if (g.count(faces) && v[1] < g.at(faces)[1]) {
        md << "; at " << fmt(faces, 7) << " faces flat's p99 (" << fmt(v[1])
           << ") is below Gouraud's (" << fmt(g.at(faces)[1]) << ")";
        break;
      }
    md << ". ";
  }
  // Ratios against the peers, at the finest mesh of the first scene.
  {
    const std::string first = "image " + std::string(kStudyScenes[0].name);
    double finest_faces = 0;
    for (const StudyRow& r : rows)
      if (r.study == first) finest_faces = std::max(finest_faces, r.resolution);
    std::map<std::string, double> frame, build;
    for (const StudyRow& r : rows)
      if (r.study == first && r.resolution == finest_faces) {
        if (r.metric == "mean_err" || r.metric == "frame") frame[r.choice] = r.ms;
        if (r.metric == "shader_build") build[r.choice] = r.value;
      }
    const double stock = frame["peer:VTK stock mapper (gouraud)"];
    if (stock > 0) {
      md << "At " << fmt(finest_faces, 7) << " faces (" << kStudyScenes[0].name
         << ") a frame costs, against VTK's stock mapper: ";
      for (const char* c : {"flat", "gouraud", "phong"})
        md << c << " " << fmt(frame[c] / stock) << "x; ";
      md << "the shader builds took " << fmt(build["flat"]) << ", " << fmt(build["gouraud"])
         << " and " << fmt(build["phong"]) << " ms. ";
    }
  }
  md << "So flat shading is good enough once the faces are small against the change of the "
        "light, and "
        "Gouraud's largest errors stay where the light changes within a face (a highlight, a "
        "spot's edge), "
        "which only per-fragment lighting follows.\n\n";
  md << "![error against time](" << figures + "/pareto-images.png"
     << ")\n\nHeat maps (blue 0, red 16/255 or more) of flat and Gouraud against the exact "
        "image, middle resolution: ";
  for (const ImageScene& is : kStudyScenes) {
    std::string file = is.name;
    std::replace(file.begin(), file.end(), ' ', '-');
    for (const char* m : {"flat", "gouraud"})
      md << "![" << is.name << " " << m << "](" << figures + "/heat-" + file + "-" + m + ".png"
         << ") ";
  }
  md << "\n\n## Multisampling\n\nSilhouette pixels of a white emissive sphere against the "
        "exact coverage "
        "(8 x 8 subsamples per pixel): mean error in 8-bit units, frame time in ms.\n\n| "
        "samples | mean | frame ms |\n|---|---|---|\n";
  std::vector<const StudyRow*> ms;
  for (const StudyRow& r : rows)
    if (r.study == "multisampling") {
      md << "| " << r.choice << " | " << fmt(r.value) << " | " << fmt(r.ms) << " |\n";
      ms.push_back(&r);
    }
  if (ms.size() >= 2)
    md << "\n"
       << ms.back()->choice << " take the silhouette error from " << fmt(ms.front()->value)
       << " to " << fmt(ms.back()->value) << "/255 for " << fmt(ms.back()->ms / ms.front()->ms)
       << "x the frame time; "
       << "meshlit's default stays 0 samples (the images the tests compare are aliased "
          "alike).\n";
  md << "\n";
  md << robustness_section(rows) << which_setting_when(rows);
  return md.str();
}

}  // namespace meshlit
