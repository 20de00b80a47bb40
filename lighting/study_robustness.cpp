#include "lighting/study.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "lighting/study_internal.hpp"
#include "meshio/normal_error.hpp"
#include "meshio/normals.hpp"

namespace meshlit {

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

using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point t) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t).count();
}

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

}  // namespace meshlit
