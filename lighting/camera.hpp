#pragma once
// The camera a scene asks for, resolved to a pose in world coordinates (docs/scene-format.md,
// `camera`). No VTK here: the adapter hands the pose to vtkCamera as it is.
//
// The framing camera looks at the bounds B of the transformed mesh:
//   focal point  the centre of B;
//   distance     r / sin(θ/2), r half of B's diagonal (0.5 where B is a point, as VTK does),
//                θ the scene's vertical view angle, or in an image taller than wide the
//                horizontal one, 2·atan(tan(view_angle/2)·width/height);
//   direction    the one `view` names, relative to the unit up vector u:
//                F = the part of +z perpendicular to u, normalized (F = ∓y where u is within
//                1e-6 of ±z), R = u × F; front F, back −F, left −R, right R, top u,
//                bottom −u, iso normalize(F + R + u);
//   view-up      u, except top (−F) and bottom (F).
// The scene's position, focal point and view-up replace the framing camera's where given.
// Then, whatever the camera: azimuth turns the position about the view-up through the focal
// point (positive: towards the camera's right); elevation turns position and view-up together
// about the camera's right axis (positive: up), which is VTK's Elevation followed by
// OrthogonalizeViewUp for |elevation| < 90 and stays defined at ±90; zoom divides the distance
// to the focal point.
//
// Errors (InputError naming `scene_file`, or "command line" when it is empty, and the JSON
// path): a position at the focal point, a view-up parallel to the view direction, a camera
// too far from its focal point for double precision.

#include <optional>
#include <string>

#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>

#include "lighting/scene.hpp"

namespace meshlit {

struct Bounds {
  glm::dvec3 lo{0}, hi{0};  // componentwise lo <= hi
};

// The box around the eight corners of `b` taken through `m` (what VTK's actor bounds are).
Bounds transformed_bounds(const Bounds& b, const glm::dmat4& m);

struct CameraPose {
  glm::dvec3 position{0, 0, 1}, focal_point{0}, view_up{0, 1, 0};  // world coordinates
  double view_angle_degrees = 30;                                  // vertical
};

CameraPose resolve_camera(const Camera& camera, const Bounds& world_bounds, int width, int height,
                          const std::string& scene_file);

// How far from the origin the camera's position and focal point may be. Not the mesh's 1e18:
// framing a mesh within 1e18 puts the camera at r / sin(θ/2), up to about 3e24 for the
// narrowest view of a 1x16384 image, and further with a zoom below 1. Eye coordinates of 1e30
// leave float eight orders of magnitude (the shaders' lengths never square them); beyond it a
// mesh of 1e18 would be far below a pixel anyway.
constexpr double kMaxCameraCoordinate = 1e30;

// A view-up counts as parallel to the view direction where the sine of the angle between them
// is at most this. The camera's right axis is their cross product: at a sine s it keeps about
// 16 + log10(s) of double's digits, so below 1e-9 less than float's 7 (what the GPU draws
// with) would be left and the image's roll would be rounding's choice.
constexpr double kViewUpMinSine = 1e-9;
// Whether the non-zero, finite `direction` and `view_up` are parallel by kViewUpMinSine,
// measured on unit vectors made by the largest component first, so that no scale of either
// (1e300, 1e-300, subnormal) overflows or underflows.
bool view_up_parallel(const glm::dvec3& direction, const glm::dvec3& view_up);

// A close-up of `box` (world coordinates) for the Diagnostics panel: the camera keeps its
// direction of view, its up vector and its angle, and moves so that the box's centre is the
// focal point and a sphere of radius max(1.5·r, min_radius), r half the box's diagonal, just
// fills the view by the framing camera's rule (distance radius / sin(θ/2), θ the smaller of
// the two angles). The instance then fills about two thirds of the view, with some of its
// surroundings; a point or a tiny edge is seen from min_radius.
CameraPose close_up(const CameraPose& now, const Bounds& box, double min_radius, int width,
                    int height);

// An up axis as the command line gives it: "+X", "-y", "Z" (sign optional, either case) or
// "x,y,z" (three finite numbers, not all zero). False for anything else.
bool parse_up(const std::string& text, glm::dvec3& up);

// The camera flags of meshlit-shot and meshlit, each over the scene's field where given.
struct CameraFlags {
  std::string up;    // --up: as parse_up reads it
  std::string view;  // --view: a Camera::View name
  std::optional<double> azimuth, elevation, zoom;
};
// Returns "" or the one-line usage error ("--up: expected ..."); `camera` is changed only then.
std::string apply_camera_flags(const CameraFlags& flags, Camera& camera);

// Names of Camera::View for flags, menus and JSON, in the enum's order.
const char* to_string(Camera::View v);
bool parse(const std::string& s, Camera::View& v);

}  // namespace meshlit
