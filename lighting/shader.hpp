#pragma once
// The GLSL for a scene, assembled from the snippets in lighting/glsl/ (one term each), holding
// only what the scene uses: the number of lights as a constant, code per light for exactly its
// terms (point or directional, attenuation only where it is not [1, 0, 0], a spot only for a
// spotlight, specular only where the light's and the material's specular are both non-zero),
// emissive and global ambient only when non-zero, the back material only with two-sided
// lighting, the reflection vector only for "phong" highlights, Phong's fold test only for a mesh
// whose normals can blend to zero (fold.hpp), the discard of clear fragments only for a side of
// alpha 0. Other uniform values are not part of the source: moving a light or changing a colour
// never changes it.
//
// The code goes into VTK 9.1's polydata shader templates as replacements of their tags (see
// vtk_scene.cpp); this file knows the tags' names but no VTK.

#include <string>
#include <vector>

#include <glm/mat3x3.hpp>

#include "lighting/scene.hpp"

namespace meshlit {

struct LightPlan {
  bool point = false;       // else at infinity
  bool attenuated = false;  // a point light with attenuation other than [1, 0, 0]
  bool spot = false;
  bool ambient = false, diffuse = false, specular = false;  // per side, see SidePlan
};

struct SidePlan {  // what one material (front or back) needs
  bool emissive = false, global_ambient = false;
  std::vector<LightPlan> lights;
  bool any_specular() const;
};

struct ShaderPlan {
  Shading shading = Shading::gouraud;
  Highlight highlight = Highlight::blinn;
  bool two_sided = false;
  SidePlan front, back;  // back only when two_sided
  std::size_t light_count = 0;
  // Phong: the face normal where the interpolated one vanishes (the contract's fold). Always
  // true from plan_shader; the view sets it false for a mesh whose normals cannot vanish
  // (fold.hpp), and the fragment shader then has no such test.
  bool fold_fallback = true;
  // VTK's template drops fragments of alpha 0 or below (a discard, which keeps llvmpipe from
  // testing depth before it shades). Alpha is the material's diffuse alpha, so only a scene
  // with a side of alpha 0 has such fragments; specialized, the others go without.
  bool discards_clear_fragments = true;
  // Flat: each face's colour evaluated per fragment, from the values of the fragment's
  // triangle, instead of once per triangle in a geometry stage. The same colours to the bit;
  // which is faster depends on triangles against pixels (flat_lit_per_fragment).
  bool flat_per_fragment = false;
  // Gouraud and Phong: the vertex shader's normal matrix meshlit's own (meshlitNormalMatrix,
  // scaled by a power of two into float's range) instead of VTK's, which is the inverse
  // transpose cast to float as it is: a model scaled by 1e-39 has entries of 1e39 there, inf in
  // float, and the mesh was lit by its ambient term alone. Set by the view where the model
  // needs it (normal_matrix_scale != 1), so that every other scene keeps VTK's bits.
  bool own_normal_matrix = false;
};

// The power of two that brings a normal matrix's largest entry into [1, 2) where it is outside
// [2^-100, 2^100] (float holds about 2^±126), else 1. The shaders normalize what it gives, so the
// scale changes no direction, and a power of two changes no bit of one.
double normal_matrix_scale(const glm::dmat3& normal_matrix);

// Whether flat shading is faster lit per fragment than per triangle for a mesh of `triangles`
// drawn triangles in a width x height image: where there are more triangles than half the
// pixels. On llvmpipe a geometry stage costs about as much per triangle as VTK's whole stock
// flat frame, and lighting a fragment about as much as lighting a triangle there; at 800x600
// the two cross near 250k triangles (docs/performance.md, "Flat shading").
bool flat_lit_per_fragment(std::size_t triangles, int width, int height);

// `specialize` false: every light gets every term (attenuation, spot, ambient, diffuse,
// specular) and both materials their emissive and global ambient: the cost of not specializing.
ShaderPlan plan_shader(const Scene& scene, const Material& front, const Material& back,
                       bool specialize);

// One substitution in VTK's shader template (or, for flat shading, the geometry shader): `tag` (e.g. "//VTK::Light::Impl") in the vertex or
// fragment shader becomes `code`. Where `code` itself begins with `tag`, VTK's own substitution
// still happens and ours follows it.
struct ShaderReplacement {
  bool vertex = false;
  std::string tag, code;
  bool geometry = false;  // `code` is the whole geometry shader (VTK's templates have none)
};

std::vector<ShaderReplacement> shader_replacements(const ShaderPlan& plan);

// The uniform names a plan's shaders use (each must be active in the linked program).
std::vector<std::string> plan_uniforms(const ShaderPlan& plan);

}  // namespace meshlit
