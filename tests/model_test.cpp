// The CPU reference of the lighting equation, term by term, against values worked out by hand
// from `docs/scene-format.md`, including its edge cases.

#include <cmath>

#include <gtest/gtest.h>

#include <glm/geometric.hpp>

#include "lighting/exact.hpp"
#include "lighting/model.hpp"
#include "lighting/study.hpp"

using namespace meshlit;

namespace {

EyeLight directional(glm::dvec3 towards) {
  EyeLight l;
  l.at_infinity = true;
  l.direction = glm::normalize(towards);
  l.ambient = Rgba(0, 0, 0, 1);
  l.diffuse = l.specular = Rgba(1, 1, 1, 1);
  return l;
}
EyeLight point(glm::dvec3 at, glm::dvec3 att = {1, 0, 0}) {
  EyeLight l = directional({0, 0, 1});
  l.at_infinity = false;
  l.position = at;
  l.attenuation = att;
  return l;
}
// Through eye_lights, as a scene's camera-frame spot: the cone's edge is set up there.
EyeLight spot(glm::dvec3 at, glm::dvec3 dir, double cutoff, double exponent) {
  Light l;
  l.position = glm::dvec4(at, 1);
  l.frame = LightFrame::camera;
  l.ambient = Rgba(0, 0, 0, 1);
  l.diffuse = l.specular = Rgba(1, 1, 1, 1);
  l.spot = Spotlight{dir, cutoff, exponent};
  return eye_lights({l}, glm::dmat4(1), glm::dmat4(1)).at(0);
}
bool finite(const Rgba& c) {
  return std::isfinite(c.r) && std::isfinite(c.g) && std::isfinite(c.b) && std::isfinite(c.a);
}
Material plastic() {
  Material m;
  m.ambient = Rgba(0.1, 0.2, 0.3, 1);
  m.diffuse = Rgba(0.5, 0.4, 0.3, 0.75);
  m.specular = Rgba(0.25, 0.25, 0.25, 1);
  m.emissive = Rgba(0, 0, 0, 1);
  m.shininess = 20;
  return m;
}
const Rgba kNoAmbient(0, 0, 0, 1);

}  // namespace

TEST(Model, headlightAtTheCentreOfASphere) {
  // The pixel at a sphere's centre facing the eye: n = l = v = h = +z, every factor 1.
  const Material m = plastic();
  const Shade s = shade({0, 0, -5}, {0, 0, 1}, m, Rgba(0.2, 0.2, 0.2, 1), {directional({0, 0, 1})},
                        Highlight::blinn);
  const glm::dvec3 want =
      glm::dvec3(m.ambient) * 0.2 + glm::dvec3(m.diffuse) + glm::dvec3(m.specular);
  EXPECT_NEAR(s.colour.r, want.r, 1e-15);
  EXPECT_NEAR(s.colour.g, want.g, 1e-15);
  EXPECT_NEAR(s.colour.b, want.b, 1e-15);
  EXPECT_EQ(s.colour.a, 0.75);  // the diffuse alpha
}

TEST(Model, emissiveOnly) {
  Material m = plastic();
  m.emissive = Rgba(0.3, 0.6, 0.9, 1);
  const Shade s = shade({0, 0, -5}, {0, 0, 1}, m, Rgba(0, 0, 0, 1), {}, Highlight::blinn);
  EXPECT_EQ(glm::dvec3(s.colour), glm::dvec3(0.3, 0.6, 0.9));
}

TEST(Model, lightOppositeTheEyeHasNoHalfwayVector) {
  // n, l along -z, the eye along +z: n.l = 1 > 0 but l + v = 0, so spec = 0 and no NaN.
  const glm::dvec3 n(0, 0, -1), l(0, 0, -1), v(0, 0, 1);
  EXPECT_EQ(specular_factor(Highlight::blinn, n, l, v, 0), 0);
  EXPECT_EQ(specular_factor(Highlight::blinn, n, l, v, 50), 0);
  const Shade s = shade({0, 0, -5}, n, plastic(), kNoAmbient, {directional(l)}, Highlight::blinn);
  EXPECT_TRUE(finite(s.colour));
  EXPECT_EQ(s.lights[0].specular, 0);
  EXPECT_EQ(s.lights[0].diffuse, 1);
}

TEST(Model, zeroToTheZeroIsOneGatedByNdotL) {
  // h perpendicular to n while n.l > 0: (n.h)^0 = 0^0 = 1.
  const glm::dvec3 n(0, 0, 1), l = glm::normalize(glm::dvec3(1, 0, 1)),
                               v = glm::normalize(glm::dvec3(1, 0, -1));
  ASSERT_NEAR(glm::dot(n, glm::normalize(l + v)), 0, 1e-16);
  EXPECT_EQ(specular_factor(Highlight::blinn, n, l, v, 0), 1);
  EXPECT_LT(specular_factor(Highlight::blinn, n, l, v, 1), 1e-15);
  // Turned away from the light: no highlight, even at shininess 0.
  EXPECT_EQ(specular_factor(Highlight::blinn, n, -l, v, 0), 0);
  EXPECT_EQ(specular_factor(Highlight::phong, n, -l, v, 0), 0);
}

TEST(Model, shininessZeroAndTenThousand) {
  const glm::dvec3 n(0, 0, 1), l = glm::normalize(glm::dvec3(0.1, 0, 1)), v(0, 0, 1);
  const double nh = glm::dot(n, glm::normalize(l + v));
  EXPECT_EQ(specular_factor(Highlight::blinn, n, l, v, 0), 1);
  // (n.h)^1e4 amplifies the last bits of n.h ten thousand times: relative 1e-10.
  EXPECT_NEAR(specular_factor(Highlight::blinn, n, l, v, 1e4) / std::pow(nh, 1e4), 1, 1e-10);
  EXPECT_TRUE(std::isfinite(specular_factor(Highlight::blinn, n, l, v, 1e30)));
  EXPECT_EQ(specular_factor(Highlight::blinn, n, n, n, 1e30), 1);  // exactly on the highlight
}

TEST(Model, phongReflectionVector) {
  // l 30 degrees from n in the xz plane, v along the mirror direction: r.v = 1.
  const double a = M_PI / 6;
  const glm::dvec3 n(0, 0, 1), l(std::sin(a), 0, std::cos(a)), v(-std::sin(a), 0, std::cos(a));
  EXPECT_NEAR(specular_factor(Highlight::phong, n, l, v, 80), 1, 1e-13);
  // Blinn at the same place: h = n, also 1; away from the mirror they differ.
  const glm::dvec3 v2 = glm::normalize(glm::dvec3(-0.2, 0, 1));
  const double r = glm::dot(2 * glm::dot(l, n) * n - l, v2);
  EXPECT_NEAR(specular_factor(Highlight::phong, n, l, v2, 5), std::pow(r, 5), 1e-14);
}

TEST(Model, spotOnTheConeEdgeIsLitOutsideIsNot) {
  // A spot at the origin pointing down -z, cutoff 60: c = -l.s = cos(angle to the axis).
  const EyeLight s = spot({0, 0, 0}, {0, 0, -1}, 60, 2);
  const glm::dvec3 on_edge(std::sqrt(3.0), 0, -1);  // exactly 60 degrees: c = 0.5
  const glm::dvec3 l = light_vector(s, on_edge, {0, 0, 1});
  ASSERT_EQ(-glm::dot(l, s.spot_direction), 0.5);
  EXPECT_EQ(spot_factor(s, l), 0.25);  // 0.5^2
  const glm::dvec3 outside(std::sqrt(3.0) * 1.0001, 0, -1);
  EXPECT_EQ(spot_factor(s, light_vector(s, outside, {0, 0, 1})), 0);
  // Outside the cone the light gives nothing at all, ambient included.
  EyeLight bright = s;
  bright.ambient = Rgba(1, 1, 1, 1);
  const Shade out = shade(outside, {0, 0, 1}, plastic(), kNoAmbient, {bright}, Highlight::blinn);
  EXPECT_EQ(glm::dvec3(out.colour), glm::dvec3(0));
}

TEST(Model, spotCutoffNinetyLightsNothingBehind) {
  const EyeLight s = spot({0, 0, 0}, {0, 0, -1}, 90, 0);
  EXPECT_EQ(spot_factor(s, light_vector(s, {1, 0, 0}, {0, 0, 1})), 1);     // exactly sideways: lit
  EXPECT_EQ(spot_factor(s, light_vector(s, {1, 0, 1e-9}, {0, 0, 1})), 0);  // just behind: not
  EXPECT_EQ(spot_factor(s, light_vector(s, {0, 0, 5}, {0, 0, 1})), 0);
}

// Exactly on the edge in real numbers, one ulp outside it in double: 45 degrees off the axis,
// c = 1/sqrt(2) rounds to 0.7071067811865475 and cos(45 degrees) to ...476. The contract lights
// the edge (an audit found the CPU reference black here and the GPU lit).
TEST(Model, spotEdgeAtFortyFiveDegreesIsLitThoughCRoundsBelowIt) {
  const EyeLight s = spot({0, 0, 1}, {0, 0, -1}, 45, 0);
  const glm::dvec3 l = light_vector(s, {1, 0, 0}, {0, 0, 1});
  ASSERT_LT(-glm::dot(l, s.spot_direction), cos_degrees(45));
  EXPECT_EQ(spot_factor(s, l), 1);
  EXPECT_EQ(spot_factor(s, light_vector(s, {1.000001, 0, 0}, {0, 0, 1})), 0);
}

// The allowance never reaches behind the spot: a cutoff just under 90 (cos 1.7e-7, less than
// the allowance) lights nothing at c < 0, as a cutoff of 90 does not.
TEST(Model, spotEdgeAllowanceStopsAtTheSpotsPlane) {
  const EyeLight s = spot({0, 0, 0}, {0, 0, -1}, 89.99999, 0);
  EXPECT_EQ(spot_factor(s, light_vector(s, {1, 0, 1e-9}, {0, 0, 1})), 0);  // just behind
  EXPECT_EQ(spot_factor(s, light_vector(s, {1, 0, -1e-3}, {0, 0, 1})), 1);
  EXPECT_EQ(spot_edge_cos(1.7e-7, kSpotEdgeFloat), 0.0);
}

// An exact axis whose c rounds a few ulps off 1, under an exponent beyond any range: 1, as c
// is 1 (pow of 1 + 2e-16 was inf, of 1 - 2e-16 was 0). Off the axis by 1e-6 it is 0.
TEST(Model, spotExponentBeyondRangeOnARoundedAxisIsOne) {
  const EyeLight s = spot({0, 0, 0}, {0, 0, -1}, 0, 1e300);
  for (double k : {1 + 2e-16, 1 - 2e-16, 1.0}) {
    const glm::dvec3 l = -s.spot_direction * k;
    EXPECT_EQ(spot_factor(s, l), 1) << "c = 1 + " << (k - 1);
  }
  EXPECT_EQ(spot_factor(s, light_vector(s, {1e-3, 0, -1000}, {0, 0, 1})), 0);
}

TEST(Model, spotCutoffZeroLightsOnlyItsAxis) {
  const EyeLight s = spot({0, 0, 0}, {0, 0, -1}, 0, 3);
  EXPECT_EQ(spot_factor(s, light_vector(s, {0, 0, -4}, {0, 0, 1})), 1);
  EXPECT_EQ(spot_factor(s, light_vector(s, {1e-6, 0, -4}, {0, 0, 1})), 0);
}

TEST(Model, pointLightOnTheSurfaceSaturatesWithoutNaN) {
  // d = 0 and attenuation [0, 0, 1]: 1 / max(0, 1e-20); l = n there.
  const EyeLight l = point({0, 0, -5}, {0, 0, 1});
  const Shade s = shade({0, 0, -5}, {0, 0, 1}, plastic(), kNoAmbient, {l}, Highlight::blinn);
  EXPECT_TRUE(finite(s.colour));
  EXPECT_EQ(s.lights[0].attenuation, 1e20);
  EXPECT_EQ(glm::dvec3(s.colour), glm::dvec3(1));  // clamped
}

TEST(Model, attenuationRatioOfTwoDistances) {
  const EyeLight l = point({0, 0, 0}, {0, 0, 1});
  const double a2 = attenuation(l, {0, 0, -2}), a6 = attenuation(l, {0, 0, -6});
  EXPECT_DOUBLE_EQ(a2 / a6, 9.0);
  const EyeLight lin = point({0, 0, 0}, {1, 0.5, 0});
  EXPECT_DOUBLE_EQ(attenuation(lin, {0, 0, -2}), 0.5);
}

TEST(Model, attenuationIgnoredAtInfinity) {
  EyeLight l = directional({0, 0, 1});
  l.attenuation = {0, 0, 100};
  EXPECT_EQ(attenuation(l, {0, 0, -1000}), 1);
}

TEST(Model, backFaceWithoutTwoSidedGetsAmbientOnly) {
  // A face turned away from the light, lit with its own normal: n.l < 0.
  Material m = plastic();
  EyeLight l = directional({0, 0, 1});
  l.ambient = Rgba(0.5, 0.5, 0.5, 1);
  const Shade s = shade({0, 0, -5}, {0, 0, -1}, m, kNoAmbient, {l}, Highlight::blinn);
  EXPECT_EQ(s.lights[0].diffuse, 0);
  EXPECT_EQ(s.lights[0].specular, 0);
  EXPECT_NEAR(s.colour.r, 0.5 * m.ambient.r, 1e-16);
}

TEST(Model, eyeAtTheLitPointUsesTheNormal) {
  const Shade s = shade({0, 0, 0}, {0, 0, 1}, plastic(), kNoAmbient, {directional({0, 0, 1})},
                        Highlight::phong);
  EXPECT_TRUE(finite(s.colour));
  EXPECT_EQ(view_vector({0, 0, 0}, {0, 1, 0}), glm::dvec3(0, 1, 0));
}

TEST(Frames, lightsGoToEyeCoordinatesByTheirFrame) {
  Light cam, world, object;
  cam.frame = LightFrame::camera;
  cam.position = {1, 2, 3, 1};
  world.frame = LightFrame::world;
  world.position = {1, 2, 3, 2};  // divided through: (0.5, 1, 1.5)
  object.frame = LightFrame::object;
  object.position = {1, 0, 0, 0};
  object.spot = Spotlight{{0, 0, -1}, 45, 1};
  const glm::dmat4 view = view_matrix({0, 0, 10}, {0, 0, 0}, {0, 1, 0});  // eye = world - (0,0,10)
  const glm::dmat4 model = model_matrix({{TransformStep::Kind::rotate, {90, 0, 0, 1}}});
  const auto e = eye_lights({cam, world, object}, view, model);
  EXPECT_EQ(e[0].position, glm::dvec3(1, 2, 3));
  EXPECT_NEAR(glm::distance(e[1].position, glm::dvec3(0.5, 1, 1.5 - 10)), 0, 1e-14);
  // The object turned 90 degrees about z: its +x light now comes from +y.
  EXPECT_NEAR(glm::distance(e[2].direction, glm::dvec3(0, 1, 0)), 0, 1e-15);
  EXPECT_NEAR(glm::distance(e[2].spot_direction, glm::dvec3(0, 0, -1)), 0, 1e-15);
  EXPECT_NEAR(e[2].spot_cos_cutoff, std::sqrt(0.5), 1e-16);
}

TEST(Frames, modelMatrixMultipliesInWrittenOrder) {
  // [rotate 90 about z, translate (1, 0, 0)]: the translation acts first, then the rotation.
  const glm::dmat4 m = model_matrix({{TransformStep::Kind::rotate, {90, 0, 0, 1}},
                                     {TransformStep::Kind::translate, {1, 0, 0, 0}}});
  const glm::dvec4 p = m * glm::dvec4(0, 0, 0, 1);
  EXPECT_NEAR(p.x, 0, 1e-15);
  EXPECT_NEAR(p.y, 1, 1e-15);
}

TEST(Frames, nonUniformScaleNormalsUseTheInverseTranspose) {
  // The plane x + y = 1 scaled by (2, 1, 1) becomes x/2 + y = 1: normal (1/2, 1, 0), not (2, 1, 0).
  const glm::dmat4 m = model_matrix({{TransformStep::Kind::scale, {2, 1, 1, 0}}});
  const glm::dvec3 n = glm::normalize(normal_matrix(m) * glm::dvec3(1, 1, 0));
  EXPECT_NEAR(glm::distance(n, glm::normalize(glm::dvec3(0.5, 1, 0))), 0, 1e-15);
}

TEST(Model, cosDegreesIsExactWhereItCanBe) {
  EXPECT_EQ(cos_degrees(90), 0);
  EXPECT_EQ(cos_degrees(60), 0.5);
  EXPECT_EQ(cos_degrees(0), 1);
  EXPECT_NEAR(cos_degrees(45), std::sqrt(0.5), 1e-16);
}

// ---------------------------------------------------------------- the exact reference

TEST(ExactSphere, centrePixelCoverageAndSelfError) {
  Scene s;
  s.lights = {Light{}};  // from +z, world frame
  s.material.diffuse = Rgba(0.8, 0.6, 0.4, 1);
  const PinholeCamera cam{{0, 0, 5}, {0, 0, 0}, {0, 1, 0}, 30};
  const int w = 81, h = 61;
  const ExactImage im = exact_sphere_image(s, cam, {0, 0, 0}, 1, w, h);
  // The centre pixel sees (0, 0, 1) with normal +z, 4 from the eye: the equation there.
  const std::size_t c = std::size_t(30) * w + 40;
  const Shade want = shade(
      {0, 0, -4}, {0, 0, 1}, resolve(Material{}, s.material), s.global_ambient,
      eye_lights(s.lights, view_matrix(cam.position, cam.focal_point, cam.view_up), glm::dmat4(1)),
      s.specular);
  for (int k = 0; k < 3; ++k)
    EXPECT_NEAR(im.colour[c][k], want.colour[k], 1e-3) << k;  // pixel centre, not exact
  EXPECT_EQ(im.coverage[c], 1);
  EXPECT_EQ(im.coverage[0], 0);
  // The silhouette's area: a disc of radius tan(asin(1/5)) / tan(15 deg) half-heights.
  const double r_px = std::tan(std::asin(0.2)) / std::tan(M_PI / 12) * h / 2;
  double area = 0;
  for (double x : im.coverage) area += x;
  EXPECT_NEAR(area / (M_PI * r_px * r_px), 1, 0.01);
  // The exact image against itself rounded to 8 bits: at most half a unit.
  std::vector<unsigned char> rgb(3 * im.colour.size());
  for (std::size_t i = 0; i < im.colour.size(); ++i)
    for (int k = 0; k < 3; ++k)
      rgb[3 * i + std::size_t(k)] = static_cast<unsigned char>(std::lround(im.colour[i][k] * 255));
  const auto [mean, p99] = image_error(rgb, im, nullptr);
  EXPECT_LE(mean, 0.5);
  EXPECT_LE(p99, 0.5);
  rgb[3 * c] = static_cast<unsigned char>(rgb[3 * c] + 40);  // one wrong pixel shows in the mean
  EXPECT_GT(image_error(rgb, im, nullptr).first, mean);
}

// Directions (w = 0 positions, spot directions) at the ends of double's range: only their
// direction matters, so nothing may overflow on the way to eye coordinates. Predicted by hand:
// the camera at (0, 0, 10) looking at the origin with up +y makes eye = world - (0, 0, 10), so
// a world direction is its own eye direction; the object turned 90 degrees about z takes
// (x, y, z) to (-y, x, z); scaled by (2, 1, 1) it takes (x, y, z) to (2x, y, z).
TEST(Frames, hugeAndTinyDirectionsKeepTheirDirection) {
  const glm::dmat4 view = view_matrix({0, 0, 10}, {0, 0, 0}, {0, 1, 0});
  struct Case {
    LightFrame frame;
    std::vector<TransformStep> transform;
    glm::dvec3 direction, want;  // want: not yet unit
  };
  const TransformStep turn{TransformStep::Kind::rotate, {90, 0, 0, 1}};
  const TransformStep stretch{TransformStep::Kind::scale, {2, 1, 1, 0}};
  const TransformStep huge{TransformStep::Kind::scale, {1e300, 1e300, 1e300, 0}};
  const Case cases[] = {
      {LightFrame::world, {}, {1.5e308, 1.5e308, -1e308}, {1.5, 1.5, -1}},
      {LightFrame::camera, {}, {-1.7e308, 1.7e308, 1.7e308}, {-1, 1, 1}},
      {LightFrame::object, {turn}, {1.5e308, 1e308, -1e308}, {-1, 1.5, -1}},
      {LightFrame::object, {stretch}, {1e308, 1e308, 0}, {2, 1, 0}},
      // The matrix's scale overflows with the vector's: 1e300 * 1e308.
      {LightFrame::object, {huge}, {1e308, 0, 1e308}, {1, 0, 1}},
      {LightFrame::world, {}, {5e-324, 0, -5e-324}, {1, 0, -1}},
      {LightFrame::object, {turn}, {1e-310, 2e-310, 0}, {-2, 1, 0}},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(testing::Message() << c.direction.x << ", " << c.direction.y << ", "
                                    << c.direction.z);
    Light at_infinity, spotlight;
    at_infinity.frame = spotlight.frame = c.frame;
    at_infinity.position = glm::dvec4(c.direction, 0);
    spotlight.position = {0, 0, 1, 1};
    spotlight.spot = Spotlight{c.direction, 30, 1};
    const auto e = eye_lights({at_infinity, spotlight}, view, model_matrix(c.transform));
    const glm::dvec3 want = c.want / std::sqrt(glm::dot(c.want, c.want));
    EXPECT_NEAR(glm::distance(e[0].direction, want), 0, 1e-15);
    EXPECT_NEAR(glm::distance(e[1].spot_direction, want), 0, 1e-15);
  }
}
