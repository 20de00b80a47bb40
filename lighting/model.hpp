#pragma once
// The lighting equation of `docs/scene-format.md` on the CPU, in double: the single C++
// statement of the model, which the GPU images are checked against. One function per term.
// Everything is in eye coordinates (the camera at the origin looking down -z).
//
//   colour = e + a_m A + sum_i att_i spot_i (a_m a_i + max(n.l_i, 0) d_m d_i + f_i spec_i s_m s_i)
//
// RGB clamped to [0, 1] at the end; alpha is d_m's. No input that passes the scene's validation
// gives a NaN or an infinity.

#include <vector>

#include <glm/mat3x3.hpp>
#include <glm/mat4x4.hpp>

#include "lighting/scene.hpp"

namespace meshlit {

// A light taken to eye coordinates for one frame (see eye_lights()).
struct EyeLight {
  glm::dvec3 position{0};   // the point, for a light not at infinity
  glm::dvec3 direction{0};  // unit, towards the light, for a light at infinity
  bool at_infinity = true;
  Rgba ambient{0}, diffuse{0}, specular{0};
  glm::dvec3 attenuation{1, 0, 0};
  bool spot = false;
  glm::dvec3 spot_direction{0, 0, -1};  // unit
  double spot_cos_cutoff = 0;           // exactly 0 for a 90-degree cutoff
  double spot_exponent = 0;
};

// A point on the cone's edge is lit (the contract), however c rounds: c is compared with
// cos(cutoff) less an allowance, kSpotEdgeDouble in the CPU reference (spot_factor), where c
// comes out 1/sqrt(2) less one ulp on a 45-degree edge, and kSpotEdgeFloat on the GPU
// (vtk_scene.cpp), where c = 1 comes out below 1. A 90-degree cutoff, cos = 0, gets none:
// nothing behind a spot is lit.
constexpr double kSpotEdgeDouble = 1e-14;  // some 50 ulps of 1
constexpr double kSpotEdgeFloat = 1e-6;    // some 16 ulps of 1: 0.08 degrees about a 0 cutoff's axis

// Float's rounding on the GPU (vtk_scene.cpp, lighting/glsl): a point within kAtPointFloat
// times the mesh's largest eye coordinate (of its box corners) of a point light or of the eye
// is at it (l = n, v = n), some 4 ulps, within which float's direction between them is noise;
// and a cosine of unit vectors within kUnitPowerFloat of 1 is 1 in x^e (unit_power.glsl), so
// that an exact highlight or spot axis is 1 under any exponent.
constexpr double kAtPointFloat = 0x1p-22;
// A point light farther in eye coordinates than 1e8 times the mesh's reach is drawn as its
// direction at this distance, with its fall-off over the mesh taken once (vtk_scene.cpp).
constexpr double kFarLight = 1e30;
constexpr double kUnitPowerFloat = 0x1p-22;  // 4 ulps below 1
constexpr double kUnitPowerDouble = 1e-14;  // the CPU reference's (model.cpp)

// The least c that is lit: cos(cutoff) less `allowance`, never below 0 (a cutoff just under 90
// must not reach behind the spot), and 0 itself for a cutoff of 90.
inline double spot_edge_cos(double cos_cutoff, double allowance) {
  return cos_cutoff - allowance > 0 ? cos_cutoff - allowance : 0.0;
}

// The model matrix M = step[0] * step[1] * ... (rotate in degrees about a normalized axis).
glm::dmat4 model_matrix(const std::vector<TransformStep>& steps);

// `steps` turned by `degrees` about the axis through `centre` along `axis` (world space): the
// steps [translate(centre), rotate(degrees, axis), translate(-centre)] put in front. Object-frame
// lights turn with them; world and camera lights do not (meshlit-shot --turntable).
std::vector<TransformStep> turned(const std::vector<TransformStep>& steps, const glm::dvec3& centre,
                                  const glm::dvec3& axis, double degrees);

// The view matrix V of a camera whose position, focal point and view-up are all known.
glm::dmat4 view_matrix(const glm::dvec3& position, const glm::dvec3& focal_point,
                       const glm::dvec3& view_up);

// Normals go by the inverse transpose of the model-view's upper 3x3 (then renormalized).
glm::dmat3 normal_matrix(const glm::dmat4& model_view);

// Each light in eye coordinates: camera-frame lights as given, world-frame ones through V,
// object-frame ones through V * M. Positions with w != 0 are divided through; directions
// (w = 0 positions, spot directions) go through the upper 3x3 of the same matrix, then are
// normalized.
std::vector<EyeLight> eye_lights(const std::vector<Light>& lights, const glm::dmat4& view,
                                 const glm::dmat4& model);

// ---- the terms

// Unit vector from P to the light; for a point light at P itself (no direction) it is n.
glm::dvec3 light_vector(const EyeLight& light, const glm::dvec3& p, const glm::dvec3& n);
// Unit vector from P to the eye (the origin); n where P is at the eye.
glm::dvec3 view_vector(const glm::dvec3& p, const glm::dvec3& n);
// 1 / max(a + b d + c d^2, 1e-20) for a point light at distance d; 1 at infinity.
double attenuation(const EyeLight& light, const glm::dvec3& p);
// 1 for a light that is not a spot; else 0 where c = -l.s < cos(cutoff), c^exponent inside
// (0^0 = 1): the edge of the cone is lit, nothing behind a spot is.
double spot_factor(const EyeLight& light, const glm::dvec3& l);
// max(n.l, 0)
double diffuse_factor(const glm::dvec3& n, const glm::dvec3& l);
// f * spec: 0 where n.l <= 0; blinn max(n.h, 0)^s with h = normalize(l + v) (0 where l + v
// = 0); phong max(r.v, 0)^s with r = 2 (l.n) n - l; 0^0 = 1.
double specular_factor(Highlight model, const glm::dvec3& n, const glm::dvec3& l,
                       const glm::dvec3& v, double shininess);

// Per light, the parts of one evaluation (the app's pixel probe shows them).
struct LightTerms {
  double attenuation = 1, spot = 1, diffuse = 0, specular = 0;
  glm::dvec3 ambient_rgb{0}, diffuse_rgb{0}, specular_rgb{0};  // after att * spot
};

struct Shade {
  Rgba colour{0};                  // clamped
  glm::dvec3 unclamped{0};         // before the clamp
  std::vector<LightTerms> lights;  // one per light
};

// The equation at P with unit normal n (already the back face's negated normal and
// `material` the back material where two-sided lighting says so).
Shade shade(const glm::dvec3& p, const glm::dvec3& n, const Material& material,
            const Rgba& global_ambient, const std::vector<EyeLight>& lights, Highlight model);

// cos of an angle in degrees, exact at 0, 60 and 90.
double cos_degrees(double degrees);

// A direction scaled to unit length without overflow or underflow; zero stays zero.
glm::dvec3 safe_normalize(const glm::dvec3& v);

}  // namespace meshlit
