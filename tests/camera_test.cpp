// Projection checks: the silhouettes meshlit draws, against silhouettes predicted from the
// scene file alone (tests/contract.hpp, never the camera VTK was given). The mesh is drawn
// emissive white on black, so a pixel is covered when its red channel is over 127.
//   sphere  a unit icosphere (20480 triangles, within 2e-4 of the sphere): the extremes of its
//           disc in x and in y, from the tangent planes through the eye, in pixels;
//   torus   any view: the box around its vertices projected by the contract's camera, which is
//           exactly the box of the polygon mesh's silhouette.
// Metric: each edge of the covered pixels' box against the prediction; threshold 1 pixel.
// A failure writes the render to the test's temporary folder.

#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPNGWriter.h>
#include <vtkRenderer.h>

#include "app/offscreen.hpp"
#include "contract.hpp"
#include "offscreen_render.hpp"
#include "lighting/scene_json.hpp"
#include "lighting/vtk_scene.hpp"
#include "meshio/generators.hpp"
#include "meshio/read.hpp"
#include "meshio/write.hpp"

using namespace meshlit;

namespace {

struct Box {
  double left = 1e9, right = -1e9, bottom = 1e9, top = -1e9;  // pixel coordinates, y up
};

struct Shot {
  std::vector<unsigned char> rgb;
  int w = 0, h = 0;
  bool covered(int x, int y) const { return rgb[3 * (std::size_t(y) * std::size_t(w) + std::size_t(x))] > 127; }
  Box box() const {  // the box around covered pixels' edges
    Box b;
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x)
        if (covered(x, y)) {
          b.left = std::min(b.left, double(x));
          b.right = std::max(b.right, x + 1.0);
          b.bottom = std::min(b.bottom, double(y));
          b.top = std::max(b.top, y + 1.0);
        }
    return b;
  }
};

Shot shoot(const LoadedMesh& mesh, const Scene& s) {
  return {test::render_offscreen(mesh, s).rgb, s.width, s.height};
}

void save(const std::string& name, const Shot& shot) {
  test::write_rgb_png(::testing::TempDir() + name + "-render.png", shot.rgb, shot.w, shot.h);
}

// Pixel edges of a box whose edges fall between pixel centres: a pixel is covered when its
// centre is inside, so the covered box is the prediction rounded to the nearest pixel edge.
void expect_box(const std::string& name, const Shot& shot, const Box& want) {
  const Box got = shot.box();
  const double worst = std::max({std::abs(got.left - want.left), std::abs(got.right - want.right),
                                 std::abs(got.bottom - want.bottom), std::abs(got.top - want.top)});
  if (!(worst <= 1.0)) {
    save(name, shot);
    ADD_FAILURE() << name << ": silhouette box x " << got.left << ".." << got.right << ", y "
                  << got.bottom << ".." << got.top << "; predicted x " << want.left << ".."
                  << want.right << ", y " << want.bottom << ".." << want.top << " (worst "
                  << worst << " px, threshold 1); render in " << ::testing::TempDir() << name
                  << "-render.png";
  }
}

Scene scene_of(const std::string& fields, const char* name) {
  return parse_scene(R"({"background": [0, 0, 0], "lights": [],
      "material": {"emissive": [1, 1, 1, 1], "ambient": [0, 0, 0, 1], "diffuse": [0, 0, 0, 1]}, )" +
                         fields + "}",
                     name);
}

// The unit sphere's disc, centred at the origin of model space, under the scene's transform.
Box sphere_disc(const Scene& s, const contract::Camera& c, const contract::V3& centre_world) {
  const glm::dvec4 e = contract::view(c) * glm::dvec4(centre_world, 1);
  const double t = std::tan(contract::rad(c.angle) / 2), aspect = double(s.width) / s.height;
  auto extremes = [](double along, double depth) {  // tan of the two tangent directions
    const double phi = std::atan2(along, depth), alpha = std::asin(1 / std::hypot(along, depth));
    return std::pair<double, double>{std::tan(phi - alpha), std::tan(phi + alpha)};
  };
  const auto [x0, x1] = extremes(e.x, -e.z);
  const auto [y0, y1] = extremes(e.y, -e.z);
  Box b;
  b.left = (x0 / (t * aspect) + 1) / 2 * s.width;
  b.right = (x1 / (t * aspect) + 1) / 2 * s.width;
  b.bottom = (y0 / t + 1) / 2 * s.height;
  b.top = (y1 / t + 1) / 2 * s.height;
  return b;
}

struct DiscCase {
  const char* name;
  const char* fields;  // size, camera, transform
};

const DiscCase kDiscCases[] = {
    {"explicitAngle15", R"("size": [200, 150], "camera": {"position": [0, 0, 11], "view_angle": 15})"},
    {"explicitAngle30", R"("size": [200, 150], "camera": {"position": [0, 0, 5], "view_angle": 30})"},
    {"explicitAngle45", R"("size": [200, 150], "camera": {"position": [0, 0, 3.5], "view_angle": 45})"},
    {"explicitAngle60", R"("size": [200, 150], "camera": {"position": [0, 0, 2.7], "view_angle": 60})"},
    {"explicitAngle90", R"("size": [200, 150], "camera": {"position": [0, 0, 2], "view_angle": 90})"},
    {"explicitOffAxis", R"("size": [200, 150], "camera": {"position": [1, 0.5, 6], "focal_point": [0.6, -0.5, 0], "view_angle": 35})"},
    {"explicitPortrait", R"("size": [120, 200], "camera": {"position": [0, 0, 5], "view_angle": 40})"},
    {"explicitZoom", R"("size": [200, 150], "camera": {"position": [0, 0, 8], "view_angle": 30, "zoom": 2})"},
    {"framingAngle20", R"("size": [200, 150], "camera": {"view_angle": 20})"},
    {"framingAngle50", R"("size": [200, 150], "camera": {"view_angle": 50})"},
    {"framingAngle90", R"("size": [200, 150], "camera": {"view_angle": 90})"},
    {"framingPortrait", R"("size": [100, 200], "camera": {"view_angle": 40})"},
    {"framingPortraitWide", R"("size": [150, 160], "camera": {"view_angle": 70})"},
    {"framingZoomed", R"("size": [200, 150], "camera": {"view_angle": 30, "zoom": 1.4})"},
    {"framingMovedMesh", R"("size": [200, 150], "camera": {"view_angle": 25}, "transform": [{"translate": [3, -2, 1]}])"},
};

class SphereDisc : public ::testing::TestWithParam<DiscCase> {};

}  // namespace

TEST_P(SphereDisc, sizeAndCentreFollowTheScene) {
  ExactSurface e = make_surface({Surface::sphere, 5, false, 1});
  const std::vector<contract::V3> points = test::points_of(e.mesh);
  const LoadedMesh sphere = as_loaded(std::move(e.mesh), "sphere");
  const Scene s = scene_of(GetParam().fields, GetParam().name);
  const contract::Camera c = contract::camera(s, points);
  const contract::V3 centre(contract::model(s.transform) * glm::dvec4(0, 0, 0, 1));
  expect_box(GetParam().name, shoot(sphere, s), sphere_disc(s, c, centre));
}

INSTANTIATE_TEST_SUITE_P(Cases, SphereDisc, ::testing::ValuesIn(kDiscCases),
                         [](const ::testing::TestParamInfo<DiscCase>& i) {
                           return std::string(i.param.name);
                         });

// A z-axis torus (R = 1, r = 0.35), stretched along x so that every view differs, z up.
struct TorusCase {
  const char* name;
  const char* camera;  // fields of "camera" besides view_up [0, 0, 1]
  enum Centre { hole, tube, either } centre;  // what the line of sight through the axis meets
};

const TorusCase kTorusCases[] = {
    {"frontEdgeOn", R"("view": "front")", TorusCase::tube},
    {"backEdgeOn", R"("view": "back")", TorusCase::tube},
    {"leftEdgeOn", R"("view": "left")", TorusCase::tube},
    {"rightEdgeOn", R"("view": "right")", TorusCase::tube},
    {"topFaceOn", R"("view": "top")", TorusCase::hole},
    {"bottomFaceOn", R"("view": "bottom")", TorusCase::hole},
    {"isoOblique", R"("view": "iso")", TorusCase::either},
    {"azimuth90EdgeOn", R"("azimuth": 90)", TorusCase::tube},
    {"elevation90FaceOn", R"("elevation": 90)", TorusCase::hole},
    {"azimuthThenElevation", R"("azimuth": 30, "elevation": 40, "view_angle": 40)", TorusCase::either},
    {"isoZoomed", R"("view": "iso", "zoom": 1.3)", TorusCase::either},
};

class TorusView : public ::testing::TestWithParam<TorusCase> {};

TEST_P(TorusView, silhouetteIsTheProjectedMesh) {
  ExactSurface e = make_surface({Surface::torus, 48, false, 1});
  const std::vector<contract::V3> points = test::points_of(e.mesh);
  const LoadedMesh torus = as_loaded(std::move(e.mesh), "torus");
  const std::string fields = std::string(R"("size": [200, 150], "transform": [{"scale": [1.6, 1, 1]}],)") +
                             R"( "camera": {"view_up": [0, 0, 1], )" + GetParam().camera + "}";
  const Scene s = scene_of(fields, GetParam().name);
  const contract::Camera c = contract::camera(s, points);
  const contract::M4 m = contract::model(s.transform);
  Box want;
  for (const contract::V3& p : points) {
    const glm::dvec2 q = contract::project(c, s.width, s.height, contract::V3(m * glm::dvec4(p, 1)));
    want.left = std::min(want.left, q.x), want.right = std::max(want.right, q.x);
    want.bottom = std::min(want.bottom, q.y), want.top = std::max(want.top, q.y);
  }
  const Shot shot = shoot(torus, s);
  expect_box(GetParam().name, shot, want);
  // Face-on, the line of sight through the axis passes through the hole; edge-on, it crosses
  // the tube twice.
  const glm::dvec2 axis = contract::project(c, s.width, s.height, contract::V3(m * glm::dvec4(0, 0, 0, 1)));
  if (GetParam().centre != TorusCase::either) {
    EXPECT_EQ(shot.covered(int(axis.x), int(axis.y)), GetParam().centre == TorusCase::tube)
        << GetParam().name << ": the centre pixel (" << int(axis.x) << ", " << int(axis.y) << ")";
  }
}

INSTANTIATE_TEST_SUITE_P(Cases, TorusView, ::testing::ValuesIn(kTorusCases),
                         [](const ::testing::TestParamInfo<TorusCase>& i) {
                           return std::string(i.param.name);
                         });
