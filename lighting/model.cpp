#include "lighting/model.hpp"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/matrix.hpp>

namespace meshlit {

glm::dvec3 safe_normalize(const glm::dvec3& v) {
  const double m = std::max({std::abs(v.x), std::abs(v.y), std::abs(v.z)});
  if (!(m > 0) || !std::isfinite(m)) return glm::dvec3(0);
  const glm::dvec3 w = v / m;
  return w / glm::length(w);
}

glm::dmat4 model_matrix(const std::vector<TransformStep>& steps) {
  glm::dmat4 m(1);
  for (const TransformStep& s : steps) {
    switch (s.kind) {
      case TransformStep::Kind::rotate:
        // By the largest component first: an axis of 1e-320 is a direction, not a NaN.
        m = glm::rotate(m, glm::radians(s.value.x),
                        safe_normalize(glm::dvec3(s.value.y, s.value.z, s.value.w)));
        break;
      case TransformStep::Kind::translate:
        m = glm::translate(m, glm::dvec3(s.value));
        break;
      case TransformStep::Kind::scale:
        m = glm::scale(m, glm::dvec3(s.value));
        break;
    }
  }
  return m;
}

std::vector<TransformStep> turned(const std::vector<TransformStep>& steps, const glm::dvec3& centre,
                                  const glm::dvec3& axis, double degrees) {
  std::vector<TransformStep> t = {{TransformStep::Kind::translate, glm::dvec4(centre, 0)},
                                  {TransformStep::Kind::rotate, glm::dvec4(degrees, axis)},
                                  {TransformStep::Kind::translate, glm::dvec4(-centre, 0)}};
  t.insert(t.end(), steps.begin(), steps.end());
  return t;
}

glm::dmat4 view_matrix(const glm::dvec3& position, const glm::dvec3& focal_point,
                       const glm::dvec3& view_up) {
  return glm::lookAt(position, focal_point, view_up);
}

glm::dmat3 normal_matrix(const glm::dmat4& model_view) {
  return glm::transpose(glm::inverse(glm::dmat3(model_view)));
}

double cos_degrees(double degrees) {
  // Exact where the cosine is a double: so that a point exactly on a 60- or 90-degree cone's
  // edge is on it (std::cos of the rounded radians gives 0.5000000000000001 and 6e-17).
  if (degrees == 0) return 1;
  if (degrees == 60) return 0.5;
  if (degrees == 90) return 0;
  return std::cos(glm::radians(degrees));
}

namespace {
// A direction through a matrix's linear part. A direction carries no scale, so the vector is
// made unit and the matrix divided by its largest entry first: the product then stays finite
// for any finite input ([1.5e308, 1.5e308, -1e308] through V or V·M overflowed to inf and
// normalized to NaN). Same direction as A·d, to rounding.
glm::dvec3 direction_through(const glm::dmat4& m, const glm::dvec3& d) {
  glm::dmat3 a(m);
  double big = 0;
  for (int c = 0; c < 3; ++c)
    for (int r = 0; r < 3; ++r) big = std::max(big, std::abs(a[c][r]));
  if (big > 0 && std::isfinite(big)) a /= big;
  return safe_normalize(a * safe_normalize(d));
}
}  // namespace

std::vector<EyeLight> eye_lights(const std::vector<Light>& lights, const glm::dmat4& view,
                                 const glm::dmat4& model) {
  std::vector<EyeLight> out;
  for (const Light& l : lights) {
    const glm::dmat4 to_eye = l.frame == LightFrame::camera  ? glm::dmat4(1)
                              : l.frame == LightFrame::world ? view
                                                             : view * model;
    EyeLight e;
    e.at_infinity = l.position.w == 0;
    if (e.at_infinity) {
      e.direction = direction_through(to_eye, glm::dvec3(l.position));
    } else {
      // Scaled by its largest coordinate k first, so that a light near double's largest does
      // not overflow in the product: to_eye * (p/k, 1/k) is the same point, over w = 1/k.
      const glm::dvec3 p = glm::dvec3(l.position) / l.position.w;
      const double k = std::max({1.0, std::abs(p.x), std::abs(p.y), std::abs(p.z)});
      const glm::dvec4 q = to_eye * glm::dvec4(p / k, 1 / k);
      e.position = glm::dvec3(q) / q.w;
      // Past double's range in eye coordinates (a frame's transform took it further): the
      // same direction at 1e300, where its distance already drowns any fall-off but a.
      if (!std::isfinite(e.position.x) || !std::isfinite(e.position.y) ||
          !std::isfinite(e.position.z))
        e.position = safe_normalize(glm::dvec3(q)) * 1e300;
    }
    e.ambient = l.ambient;
    e.diffuse = l.diffuse;
    e.specular = l.specular;
    e.attenuation = l.attenuation;
    if (l.spot) {
      e.spot = true;
      e.spot_direction = direction_through(to_eye, l.spot->direction);
      e.spot_cos_cutoff = cos_degrees(l.spot->cutoff_degrees);
      e.spot_exponent = l.spot->exponent;
    }
    out.push_back(e);
  }
  return out;
}

glm::dvec3 light_vector(const EyeLight& light, const glm::dvec3& p, const glm::dvec3& n) {
  if (light.at_infinity) return light.direction;
  const glm::dvec3 l = safe_normalize(light.position - p);
  return l == glm::dvec3(0) ? n : l;
}

glm::dvec3 view_vector(const glm::dvec3& p, const glm::dvec3& n) {
  const glm::dvec3 v = safe_normalize(-p);
  return v == glm::dvec3(0) ? n : v;
}

double attenuation(const EyeLight& light, const glm::dvec3& p) {
  if (light.at_infinity) return 1;
  // The length by the largest component first: |1e300 ...|^2 would overflow to inf.
  const glm::dvec3 to_light = light.position - p;
  const double m = std::max({std::abs(to_light.x), std::abs(to_light.y), std::abs(to_light.z)});
  const double d = m > 0 ? m * glm::length(to_light / m) : 0;
  const glm::dvec3& k = light.attenuation;
  return 1 / std::max(k.x + k.y * d + k.z * d * d, 1e-20);
}

namespace {
// x^e for a cosine x of unit vectors, e >= 0, with 0^0 = 1. Within kUnitPowerDouble of 1 it
// is 1, as on the GPU with float's allowance (model.hpp): a rounding above 1 would make
// x^1e300 inf, below it 0, where the exact value is 1.
double power(double x, double e) {
  if (e == 0) return 1.0;
  return x >= 1 - kUnitPowerDouble ? 1.0 : std::pow(std::max(x, 0.0), e);
}
}  // namespace

double spot_factor(const EyeLight& light, const glm::dvec3& l) {
  if (!light.spot) return 1;
  const double c = -glm::dot(l, light.spot_direction);
  if (c < spot_edge_cos(light.spot_cos_cutoff, kSpotEdgeDouble)) return 0;
  return power(c, light.spot_exponent);
}

double diffuse_factor(const glm::dvec3& n, const glm::dvec3& l) {
  return std::max(glm::dot(n, l), 0.0);
}

double specular_factor(Highlight model, const glm::dvec3& n, const glm::dvec3& l,
                       const glm::dvec3& v, double shininess) {
  if (!(glm::dot(n, l) > 0)) return 0;  // f_i
  if (model == Highlight::blinn) {
    const glm::dvec3 h = safe_normalize(l + v);
    if (h == glm::dvec3(0)) return 0;  // l = -v: no halfway vector
    return power(glm::dot(n, h), shininess);
  }
  const glm::dvec3 r = 2 * glm::dot(l, n) * n - l;
  return power(glm::dot(r, v), shininess);
}

Shade shade(const glm::dvec3& p, const glm::dvec3& n, const Material& m, const Rgba& global_ambient,
            const std::vector<EyeLight>& lights, Highlight model) {
  Shade s;
  glm::dvec3 c = glm::dvec3(m.emissive) + glm::dvec3(m.ambient) * glm::dvec3(global_ambient);
  const glm::dvec3 v = view_vector(p, n);
  for (const EyeLight& light : lights) {
    LightTerms t;
    const glm::dvec3 l = light_vector(light, p, n);
    t.attenuation = attenuation(light, p);
    t.spot = spot_factor(light, l);
    t.diffuse = diffuse_factor(n, l);
    t.specular = specular_factor(model, n, l, v, m.shininess);
    const double k = t.attenuation * t.spot;
    t.ambient_rgb = k * glm::dvec3(m.ambient) * glm::dvec3(light.ambient);
    t.diffuse_rgb = k * t.diffuse * glm::dvec3(m.diffuse) * glm::dvec3(light.diffuse);
    t.specular_rgb = k * t.specular * glm::dvec3(m.specular) * glm::dvec3(light.specular);
    c += t.ambient_rgb + t.diffuse_rgb + t.specular_rgb;
    s.lights.push_back(t);
  }
  s.unclamped = c;
  s.colour = Rgba(glm::clamp(c, 0.0, 1.0), m.diffuse.a);
  return s;
}

}  // namespace meshlit
