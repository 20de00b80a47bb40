#pragma once
// A scene: the mesh, camera, model transform, lights and materials of `docs/scene-format.md`
// (format version 1), as plain data. Every default here is the contract's. Colours are linear
// RGBA; angles in degrees; positions in the frame their light names.

#include <array>
#include <optional>
#include <string>
#include <vector>

#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

namespace meshlit {

using Rgb = glm::dvec3;
using Rgba = glm::dvec4;

// Fields left out take their value from the framing camera (the transformed mesh's bounds,
// as vtkRenderer::ResetCamera frames them, with this view angle), see resolve_camera() in
// camera.hpp.
struct Camera {
  enum class View { front, back, left, right, top, bottom, iso };
  std::optional<glm::dvec3> position, focal_point, view_up;
  double view_angle_degrees = 30;                       // vertical field of view, 1..179
  std::optional<std::array<double, 2>> clipping_range;  // near, far: 0 < near < far
  View view = View::front;  // where the framing camera sits; ignored where position is given
  double azimuth_degrees = 0, elevation_degrees = 0;  // applied in this order, then zoom
  double zoom = 1;                                    // > 0: the distance is divided by it
};

// One factor of the model matrix M = steps[0] * steps[1] * ...: the last acts first.
struct TransformStep {
  enum class Kind { rotate, translate, scale };
  Kind kind = Kind::translate;
  // rotate: (degrees, axis x, y, z) with a non-zero axis; translate: (x, y, z, -);
  // scale: (sx, sy, sz, -), each non-zero.
  glm::dvec4 value{0};
};

enum class Shading { flat, gouraud, phong };
enum class Highlight { blinn, phong };  // the scene's "specular" field
enum class LightFrame { camera, world, object };
enum class VertexNormalSource { uniform, area, angle, max, file };
enum class FaceNormalSource { newell, cross };

struct NormalSettings {
  FaceNormalSource face = FaceNormalSource::newell;
  VertexNormalSource vertex = VertexNormalSource::uniform;
  double crease_angle_degrees = 180;  // 0..180; 180 never splits
};

struct Spotlight {
  glm::dvec3 direction{0, 0, -1};  // non-zero, in the light's frame
  double cutoff_degrees = 90;      // 0..90
  double exponent = 0;             // >= 0
};

struct Light {
  glm::dvec4 position{0, 0, 1, 0};  // homogeneous; w = 0: at infinity, towards (x, y, z)
  LightFrame frame = LightFrame::world;
  Rgba ambient{0, 0, 0, 1}, diffuse{1, 1, 1, 1}, specular{1, 1, 1, 1};  // each component >= 0
  glm::dvec3 attenuation{1, 0, 0};  // a + b d + c d^2; each >= 0, not all 0; unused when w = 0
  std::optional<Spotlight> spot;

  bool at_infinity() const { return position.w == 0; }
};

// The light a scene gets when it says nothing about lights: a headlight.
Light headlight();

struct Material {  // OpenGL's defaults
  Rgba ambient{0.2, 0.2, 0.2, 1}, diffuse{0.8, 0.8, 0.8, 1}, specular{0, 0, 0, 1},
      emissive{0, 0, 0, 1};  // each component in [0, 1]
  double shininess = 0;      // >= 0
};

// Material fields a scene (or an MTL file) sets; the rest come from below (see resolve()).
struct MaterialOverrides {
  std::optional<Rgba> ambient, diffuse, specular, emissive;
  std::optional<double> shininess;
  bool empty() const { return !ambient && !diffuse && !specular && !emissive && !shininess; }
};

// `base` with every field `over` sets replaced.
Material resolve(const Material& base, const MaterialOverrides& over);
// `over` on top of `under`, field by field (`over` wins).
MaterialOverrides layered(const MaterialOverrides& under, const MaterialOverrides& over);

struct Scene {
  std::string file;               // the file it was read from, for errors ("" if made in code)
  std::string mesh;               // as written in the file: relative to the scene file's folder
  int width = 800, height = 600;  // each 1..16384
  Rgb background{0, 0, 0};
  Camera camera;
  std::vector<TransformStep> transform;
  Shading shading = Shading::gouraud;
  Highlight specular = Highlight::blinn;
  NormalSettings normals;
  bool two_sided = false;
  Rgba global_ambient{0.2, 0.2, 0.2, 1};
  std::vector<Light> lights = {headlight()};  // at most kMaxLights
  MaterialOverrides material;       // over OpenGL's defaults, or over the mesh's MTL material
  MaterialOverrides back_material;  // over the front material, field by field

  static constexpr std::size_t kMaxLights = 8;
};

}  // namespace meshlit
