#pragma once
// The contract's fold: where Phong shading's interpolated normal vanishes, the face normal
// lights the fragment (docs/scene-format.md, "n"). Finding that out costs every fragment of
// every Phong frame a test and a face normal from screen derivatives (about a tenth of a 20k
// frame on llvmpipe, docs/performance.md), yet on most meshes no blend of a triangle's vertex
// normals can vanish. These say, on the CPU and once a mesh, whether one can, so that the
// shader for a mesh where none can leaves the fallback out (shader.hpp, ShaderPlan::fold_fallback).
//
// Why a bound suffices. Let a drawn triangle's vertex normals n0, n1, n2 be unit, and u a unit
// vector with u . n_i >= c > 0 for each (here u is their normalized mean: c is then the
// triangle's clearance). The GPU blends the eye normals A n_i / |A n_i| (A: the normal matrix,
// the inverse transpose of the model-view's 3x3) with weights w_i >= 0 summing to 1. That blend
// is A x with x = sum_i (w_i / |A n_i|) n_i, and |x| >= x . u >= c sum_i w_i / |A n_i| >=
// c / sigma_max(A), so |A x| >= c sigma_min(A) / sigma_max(A) = c / cond(A). The camera's
// rotation changes neither, so cond(A) is the model matrix's: the answer holds for every view.
// (A cube's corner normals, whose diagonal pairs meet at 109 degrees, have a clearance of 0.52.)

#include <cstddef>
#include <cstdint>

#include <glm/mat3x3.hpp>

namespace meshlit {

// A blend shorter than this is taken as one that may vanish: float's interpolation and
// normalization move a unit normal by some 1e-6 at worst, so a blend bounded away from 0 by
// 1e-3 cannot round to the zero vector.
constexpr double kFoldMargin = 1e-3;

// The bound is about directions; the GPU's normal matrix is in float, where a scale below about
// 1e-38 flushes a normal to zero. Its singular values must lie within these (with room for the
// products of the vertex shader), or the test stays.
constexpr double kNormalMatrixFloatRange[2] = {1e-34, 1e34};

// The smallest clearance (above) over `triangles` triangles of three vertex indices each
// (`corners`) into `normals` (xyz floats a vertex): min over the triangles of min_i u . n_i,
// with n_i the unit vertex normals and u their normalized sum. -1 where a triangle has a zero
// or non-finite normal, or normals summing to zero; 1 for no triangle. The indices are the
// caller's (asserted below `vertices` in debug builds).
double min_normal_clearance(const float* normals, std::size_t vertices,
                            const std::int32_t* corners, std::size_t triangles);

// Whether some blend of a triangle's normals may come within kFoldMargin of vanishing under
// `model_linear` (the model matrix's 3x3; a singular one, or a clearance at or below 0, may):
// false only where clearance / cond(model_linear) > kFoldMargin, cond bounded above by
// |M|_F |M^-1|_F, and the normal matrix's scale is within kNormalMatrixFloatRange (1 / |M|_F
// and |M^-1|_F bound it). Multisampling is the caller's: a pixel's one fragment is shaded at its
// centre, which can lie outside a thin triangle, where the weights are not all >= 0.
bool interpolated_normal_may_vanish(double clearance, const glm::dmat3& model_linear);

}  // namespace meshlit
