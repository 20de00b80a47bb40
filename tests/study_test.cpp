// The accuracy study's own pieces: the exact normal it measures the forms against, and the
// CSV's columns named from each choice.

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "lighting/study.hpp"
#include "meshio/normals.hpp"

using namespace meshlit;

namespace {

// Exactly representable shifts: every coordinate of o + q is exact (checked), so the exact
// normal of the moved polygon is the hand-made one of q.
const Vec3d kFar(1e6 + 0.123456789, -5e5 + 0.987654321, 2.5e5 + 0.5);
const Vec3d kVeryFar(1e12 + 0.123456789, -5e11 + 0.987654321, 2.5e11 + 0.3);

std::vector<Vec3d> moved(std::vector<Vec3d> q, const Vec3d& o) {
  for (Vec3d& p : q) {
    const Vec3d m = p + o;
    for (int k = 0; k < 3; ++k) EXPECT_EQ(m[k] - o[k], p[k]) << "the shift is not exact";
    p = m;
  }
  return q;
}
std::vector<Vec3d> scaled(std::vector<Vec3d> q, int e) {
  for (Vec3d& p : q)
    for (int k = 0; k < 3; ++k) p[k] = std::ldexp(p[k], e);
  return q;
}

// The textbook sum p_i x p_(i+1) in double: what the exact reference must not be.
Vec3d origin_newell(const std::vector<Vec3d>& p) {
  Vec3d n(0);
  for (std::size_t i = 0; i < p.size(); ++i) n += OpenMesh::cross(p[i], p[(i + 1) % p.size()]);
  return n;
}

struct ExactCase {
  std::string name;
  std::vector<Vec3d> points;
  std::size_t n;  // points taken (3: the first triangle, the cross product's)
  Vec3d want;     // unit, by hand; zero for an exactly degenerate polygon
  bool naive_fails;  // the origin sum in double is off by more than 1e-12 radians, or lost
};

std::vector<ExactCase> exact_cases() {
  const std::vector<Vec3d> course = {{6, 1, 4}, {7, 0, 9}, {1, 1, 2}};
  const std::vector<Vec3d> quad = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0.25}, {0, 1, 0}};
  const Vec3d quad_n = Vec3d(-0.25, -0.25, 2).normalized();
  const std::vector<Vec3d> needle = {{0, 0, 0}, {1, 0, 0}, {1, std::ldexp(1.0, -30), 0}};
  const std::vector<Vec3d> line = {{0, 0, 0}, {0.375, -0.625, 0.8125}, {1.125, -1.875, 2.4375}};
  // A skew quad of short dyadic coordinates: its sum p_i x p_(i+1) in double is exact (every
  // product and sum fits in a few bits), so the double formula at the origin is the hand answer.
  const std::vector<Vec3d> skew = {
      {0, 0, 0}, {1, 0.5, 0.25}, {0.75, 1.25, 0.5}, {-0.25, 1, 0.125}};
  const Vec3d skew_n = origin_newell(skew).normalized();
  return {
      {"courseExample", course, 3, Vec3d(2, -23, -5).normalized(), false},
      {"courseExampleAt2pow700", scaled(course, 700), 3, Vec3d(2, -23, -5).normalized(), true},
      {"courseExampleAt2powMinus700", scaled(course, -700), 3, Vec3d(2, -23, -5).normalized(),
       true},
      {"nonPlanarQuadNewell", quad, 4, quad_n, false},
      {"nonPlanarQuadFirstTriangle", quad, 3, Vec3d(0, -0.25, 1).normalized(), false},
      // Its products cancel in pairs, so that even the double sum at the origin is exact here.
      {"nonPlanarQuadFarFromOrigin", moved(quad, kFar), 4, quad_n, false},
      {"needleFarFromOrigin", moved(needle, kFar), 3, Vec3d(0, 0, 1), true},
      // At 1e6 its products happen to round alike; at 1e12 the double sum is lost in rounding.
      {"skewQuadFarFromOrigin", moved(skew, kFar), 4, skew_n, false},
      {"skewQuadVeryFarFromOrigin", moved(skew, kVeryFar), 4, skew_n, true},
      {"collinearFarFromOriginIsExactlyZero", moved(line, kFar), 3, Vec3d(0), true},
  };
}

}  // namespace

TEST(ExactNewellUnit, handMadeNormalsHoldWhereDoubleFails) {
  for (const ExactCase& c : exact_cases()) {
    SCOPED_TRACE(c.name);
    const Vec3d got = exact_newell_unit(c.points.data(), c.n);
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(got[k], c.want[k], 4e-16) << k;
    // The case is a hard one: the textbook sum in double does not get there.
    std::vector<Vec3d> first(c.points.begin(), c.points.begin() + long(c.n));
    const Vec3d naive = origin_newell(first);
    const bool naive_ok = c.want.sqrnorm() == 0
                              ? naive.sqrnorm() == 0
                              : std::isfinite(naive.sqrnorm()) && naive.sqrnorm() > 0 &&
                                    angle_between(naive, c.want) < 1e-12;
    EXPECT_EQ(!naive_ok, c.naive_fails) << naive << " at " << angle_between(naive, c.want);
  }
}

TEST(ExactNewellUnit, refusesWhatItCannotDoExactly) {
  const Vec3d inf(HUGE_VAL, 0, 0);
  const std::vector<Vec3d> a = {{0, 0, 0}, inf, {0, 1, 0}};
  EXPECT_THROW(exact_newell_unit(a.data(), 3), std::domain_error);
  const std::vector<Vec3d> b = {{0, 0, 0}, {1, 0, 0}, {0, 1e-300, 0}};  // products would underflow
  EXPECT_THROW(exact_newell_unit(b.data(), 3), std::domain_error);
  const std::vector<Vec3d> zero = {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}};
  EXPECT_EQ(exact_newell_unit(zero.data(), 3), Vec3d(0));
}

namespace {

struct ColumnsCase {
  std::string study, choice;
  ChoiceColumns want;
};

std::vector<ColumnsCase> columns_cases() {
  return {
      {"normals", "newell+uniform+double", {"", "", "newell", "uniform", "double", "off", "", "meshlit"}},
      {"normals", "cross+max+float", {"", "", "cross", "max", "float", "off", "", "meshlit"}},
      {"normals", "newell+angle+double+crease60", {"", "", "newell", "angle", "double", "60", "", "meshlit"}},
      {"normals", "peer:OpenMesh update_normals", {"", "", "", "", "", "", "", "OpenMesh update_normals"}},
      {"image tight highlight", "flat", {"flat", "blinn", "newell", "", "double", "off", "0", "meshlit"}},
      {"image near light", "gouraud", {"gouraud", "blinn", "newell", "uniform", "double", "off", "0", "meshlit"}},
      {"image spotlight edge", "phong", {"phong", "blinn", "newell", "uniform", "double", "off", "0", "meshlit"}},
      {"image tight highlight", "phong+phong highlight", {"phong", "phong", "newell", "uniform", "double", "off", "0", "meshlit"}},
      {"image tight highlight", "gouraud (lighting cpu)", {"gouraud", "blinn", "newell", "uniform", "double", "off", "0", "meshlit (lighting on the cpu)"}},
      {"image tight highlight", "peer:VTK stock mapper (gouraud)", {"gouraud", "", "", "", "", "", "0", "VTK stock mapper"}},
      {"multisampling", "4 samples", {"", "", "", "", "", "", "4", "meshlit"}},
      {"robustness", "naive cross (float)", {"", "", "cross", "", "float", "", "", "naive"}},
      {"robustness", "Newell at the origin", {"", "", "newell", "", "double", "", "", "naive"}},
      {"robustness", "meshlit Newell", {"", "", "newell", "", "double", "", "", "meshlit"}},
  };
}

}  // namespace

TEST(ChoiceColumns, everyChoiceOfTheStudySplitsIntoItsColumns) {
  for (const ColumnsCase& c : columns_cases()) {
    SCOPED_TRACE(c.study + ": " + c.choice);
    const ChoiceColumns got = choice_columns(c.study, c.choice);
    EXPECT_EQ(got.shading, c.want.shading);
    EXPECT_EQ(got.highlight, c.want.highlight);
    EXPECT_EQ(got.face, c.want.face);
    EXPECT_EQ(got.weighting, c.want.weighting);
    EXPECT_EQ(got.precision, c.want.precision);
    EXPECT_EQ(got.crease, c.want.crease);
    EXPECT_EQ(got.samples, c.want.samples);
    EXPECT_EQ(got.implementation, c.want.implementation);
  }
}

TEST(ChoiceColumns, aChoiceTheStudyDoesNotMakeIsRefused) {
  for (const auto& [study, choice] : std::vector<std::pair<std::string, std::string>>{
           {"normals", "newell+angle"},
           {"normals", "newell+angle+half"},
           {"normals", "newell+angle+double+crease"},
           {"normals", "gouraud"},
           {"image tight highlight", "phong+blinn"},
           {"multisampling", "four samples"},
           {"robustness", "cross"},
           {"no such study", "flat"}}) {
    SCOPED_TRACE(study + ": " + choice);
    EXPECT_THROW(choice_columns(study, choice), std::invalid_argument);
  }
}

TEST(StudyCsv, headerAndARowInColumns) {
  const std::vector<StudyRow> rows = {
      {"image tight highlight", "phong+phong highlight", "sphere", 1280, "mean_err", 0.5, 3.25},
      {"robustness", "meshlit cross", "cap triangle 1e-7 high", 1e6, "error_deg", std::nan(""), 7}};
  EXPECT_EQ(study_csv(rows),
            "study,shading,highlight,face,weighting,precision,crease,samples,implementation,"
            "subject,faces,metric,value,ms\n"
            "image tight highlight,phong,phong,newell,uniform,double,off,0,meshlit,sphere,1280,"
            "mean_err,0.5,3.25\n"
            "robustness,,,cross,,double,,,meshlit,cap triangle 1e-7 high,1000000,error_deg,nan,7\n");
  EXPECT_THROW(study_csv({{"normals", "newell+uniform+double", "a, b", 1, "mean_deg", 0, 0}}),
               std::invalid_argument);
}
