// lighting/fold.hpp: whether Phong's interpolated normal can vanish on a mesh. Every expected
// value is worked out by hand from the triangle's normals (the header's bound), never from the
// code under test.

#include <cmath>
#include <cstdint>
#include <vector>

#include <glm/gtc/matrix_transform.hpp>
#include <gtest/gtest.h>

#include "lighting/fold.hpp"

namespace meshlit {
namespace {

struct Case {
  const char* name;
  std::vector<float> normals;  // three a triangle, one triangle
  double clearance;            // min_i u . n_i, u the unit mean of the unit normals
};

const double r3 = std::sqrt(3.0), r33 = std::sqrt(33.0);

TEST(FoldClearance, byHand) {
  const std::vector<Case> cases = {
      {"allTheSame", {0, 0, 1, 0, 0, 1, 0, 0, 1}, 1},
      // A cube face's fan triangle: corners (1,1,1), (-1,1,1), (-1,-1,1); their sum (-1,1,3)/sqrt(3)
      // gives u . n = 3/sqrt(33) at the first and last (their mutual angle is 109 degrees).
      {"cubeFaceDiagonal", {1, 1, 1, -1, 1, 1, -1, -1, 1}, 3 / r33},
      // Lengths do not count: the same normals scaled.
      {"unnormalizedStored", {2, 2, 2, -0.5f, 0.5f, 0.5f, -7, -7, 7}, 3 / r33},
      // +z and -z blend to zero half way: the third normal (x) makes the sum (1,0,0): 0, 0, 1.
      {"opposedPair", {0, 0, 1, 0, 0, -1, 1, 0, 0}, 0},
      // Three directions 120 degrees apart in a plane sum to zero: -1.
      {"sumsToZero", {1, 0, 0, -0.5f, float(r3 / 2), 0, -0.5f, -float(r3 / 2), 0}, -1},
      {"zeroNormal", {0, 0, 1, 0, 0, 0, 0, 0, 1}, -1},
      {"infiniteNormal", {0, 0, 1, INFINITY, 0, 0, 0, 0, 1}, -1},
      {"nanNormal", {0, 0, 1, NAN, 0, 0, 0, 0, 1}, -1},
      // Two at right angles and their bisector: the sum of x, y and (x+y)/sqrt(2) is
      // (1 + 1/sqrt2)(1, 1, 0), so u = (1,1,0)/sqrt2 and u . x = u . y = 1/sqrt2.
      {"rightAngle", {1, 0, 0, 0, 1, 0, float(1 / std::sqrt(2.0)), float(1 / std::sqrt(2.0)), 0},
       1 / std::sqrt(2.0)},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    const std::int32_t corners[3] = {0, 1, 2};
    EXPECT_NEAR(min_normal_clearance(c.normals.data(), 3, corners, 1), c.clearance, 1e-7);
  }
}

// The smallest over triangles, each triangle's own corners (shared vertices indexed again).
TEST(FoldClearance, smallestOverTheTrianglesThroughTheirIndices) {
  const std::vector<float> normals = {0, 0, 1, 0, 0, 1, 0, 0, 1, 1, 1, 1, -1, 1, 1, -1, -1, 1};
  const std::int32_t corners[6] = {0, 1, 2, 3, 4, 5};
  EXPECT_NEAR(min_normal_clearance(normals.data(), 6, corners, 2), 3 / r33, 1e-7);
  EXPECT_NEAR(min_normal_clearance(normals.data(), 6, corners, 1), 1, 1e-7);
  const std::int32_t shared[6] = {0, 1, 2, 0, 1, 2};  // the cube corners never drawn
  EXPECT_NEAR(min_normal_clearance(normals.data(), 6, shared, 2), 1, 1e-7);
  EXPECT_EQ(min_normal_clearance(normals.data(), 6, corners, 0), 1);  // nothing drawn
}

// The clearance over cond(M) against kFoldMargin (1e-3); cond(M) <= |M|_F |M^-1|_F, which for
// diag(a, b, c) is sqrt(a^2 + b^2 + c^2) sqrt(1/a^2 + 1/b^2 + 1/c^2).
TEST(FoldVanish, clearanceAgainstTheModelMatrixsCondition) {
  const glm::dmat3 identity(1);
  struct Row {
    const char* name;
    double clearance;
    glm::dmat3 model;
    bool may_vanish;
  };
  const std::vector<Row> rows = {
      {"cubeUntransformed", 3 / r33, identity, false},  // 0.52 / 3 > 1e-3
      {"uniformScaleTiny", 3 / r33, glm::dmat3(1e-30), false},
      {"uniformScaleHuge", 3 / r33, glm::dmat3(1e30), false},
      {"mirrored", 3 / r33, glm::dmat3(glm::scale(glm::dmat4(1), glm::dvec3(-1, 1, 1))), false},
      {"rotated", 0.01, glm::dmat3(glm::rotate(glm::dmat4(1), 1.0, glm::dvec3(1, 2, 3))), false},
      // 0.01 / 3 = 3.3e-3 is past the margin; 0.002 / 3 is not.
      {"smallClearance", 0.002, identity, true},
      // diag(1, 1, 1e-4): the bound is about 1.4 * 1e4, so 0.52 / 1.4e4 < 1e-3.
      {"squashedFlat", 3 / r33, glm::dmat3(glm::dvec3(1, 0, 0), glm::dvec3(0, 1, 0), glm::dvec3(0, 0, 1e-4)), true},
      // diag(1, 1, 0.1): about 14.2: 0.52 / 14.2 = 0.037, clear.
      {"squashedALittle", 3 / r33, glm::dmat3(glm::dvec3(1, 0, 0), glm::dvec3(0, 1, 0), glm::dvec3(0, 0, 0.1)), false},
      {"zeroClearance", 0, identity, true},
      {"noClearance", -1, identity, true},
      {"singular", 1, glm::dmat3(glm::dvec3(1, 0, 0), glm::dvec3(0, 1, 0), glm::dvec3(0, 0, 0)), true},
      // Its determinant overflows double: taken as may vanish (no bound), though cond is 1.
      {"entriesPastDoublesSquare", 1, glm::dmat3(1e200), true},
      // A uniform scale of 1e36: the normal matrix is 1e-36, where float cannot hold a unit
      // normal's image through it (1 / |M|_F = 5.8e-37 < 1e-34); and 1e-36 the other way
      // (|M^-1|_F = 1.7e36 > 1e34). 1e-30 and 1e30 above are within both.
      {"normalMatrixBelowFloat", 1, glm::dmat3(1e36), true},
      {"normalMatrixAboveFloat", 1, glm::dmat3(1e-36), true},
  };
  for (const Row& r : rows) {
    SCOPED_TRACE(r.name);
    EXPECT_EQ(interpolated_normal_may_vanish(r.clearance, r.model), r.may_vanish);
  }
}

}  // namespace
}  // namespace meshlit
