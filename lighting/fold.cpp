#include "lighting/fold.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>

#include <glm/matrix.hpp>

namespace meshlit {

double min_normal_clearance(const float* normals, std::size_t vertices,
                            const std::int32_t* corners, std::size_t triangles) {
  (void)vertices;
  double lowest = 1;
  for (std::size_t t = 0; t < triangles; ++t) {
    glm::dvec3 n[3];
    for (int k = 0; k < 3; ++k) {
      const std::int32_t v = corners[3 * t + k];
      assert(v >= 0 && std::size_t(v) < vertices);
      const float* p = normals + 3 * std::size_t(v);
      n[k] = glm::dvec3(p[0], p[1], p[2]);
      const double len = glm::length(n[k]);  // float's range squared stays within double's
      if (!(len > 0) || !std::isfinite(len)) return -1;
      n[k] /= len;
    }
    const glm::dvec3 sum = n[0] + n[1] + n[2];
    const double len = glm::length(sum);
    if (!(len > 0)) return -1;
    for (int k = 0; k < 3; ++k) lowest = std::min(lowest, glm::dot(n[k], sum) / len);
  }
  return lowest;
}

bool interpolated_normal_may_vanish(double clearance, const glm::dmat3& model_linear) {
  if (!(clearance > 0)) return true;
  const double det = glm::determinant(model_linear);
  if (!(std::abs(det) > 0) || !std::isfinite(det)) return true;
  auto frobenius = [](const glm::dmat3& m) {
    double s = 0;
    for (int c = 0; c < 3; ++c) s += glm::dot(m[c], m[c]);
    return std::sqrt(s);
  };
  const double size = frobenius(model_linear), inverse_size = frobenius(glm::inverse(model_linear));
  // The normal matrix (M's inverse transpose, in float) has singular values between
  // 1 / sigma_max(M) >= 1 / |M|_F and 1 / sigma_min(M) <= |M^-1|_F: past float's normal range a
  // unit normal could come out as the zero vector, whatever its direction.
  if (!(1 / size >= kNormalMatrixFloatRange[0]) || !(inverse_size <= kNormalMatrixFloatRange[1]))
    return true;
  const double cond = size * inverse_size;
  if (!std::isfinite(cond)) return true;
  return !(clearance / cond > kFoldMargin);
}

}  // namespace meshlit
