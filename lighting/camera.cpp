#include "lighting/camera.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>

#include <glm/geometric.hpp>
#include <glm/trigonometric.hpp>

#include "meshio/errors.hpp"

namespace meshlit {

namespace {

constexpr const char* kViewNames[] = {"front", "back", "left", "right", "top", "bottom", "iso"};

// v turned by `degrees` about the unit `axis` (right-handed), by Rodrigues' formula.
glm::dvec3 rotated(const glm::dvec3& v, const glm::dvec3& axis, double degrees) {
  const double a = glm::radians(degrees), c = std::cos(a), s = std::sin(a);
  return v * c + glm::cross(axis, v) * s + axis * (glm::dot(axis, v) * (1 - c));
}

bool finite(const glm::dvec3& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

// Unit vector by the largest component first, so that neither 1e-320 nor 1e300 loses it.
glm::dvec3 unit(const glm::dvec3& v) {
  const double m = std::max({std::abs(v.x), std::abs(v.y), std::abs(v.z)});
  const glm::dvec3 w = v / m;
  return w / glm::length(w);
}

}  // namespace

Bounds transformed_bounds(const Bounds& b, const glm::dmat4& m) {
  Bounds out{glm::dvec3(HUGE_VAL), glm::dvec3(-HUGE_VAL)};
  for (int k = 0; k < 8; ++k) {
    const glm::dvec4 corner((k & 1) ? b.hi.x : b.lo.x, (k & 2) ? b.hi.y : b.lo.y,
                            (k & 4) ? b.hi.z : b.lo.z, 1);
    const glm::dvec3 p(m * corner);
    out.lo = glm::min(out.lo, p);
    out.hi = glm::max(out.hi, p);
  }
  return out;
}

bool view_up_parallel(const glm::dvec3& direction, const glm::dvec3& view_up) {
  return glm::length(glm::cross(unit(direction), unit(view_up))) <= kViewUpMinSine;
}

CameraPose close_up(const CameraPose& now, const Bounds& box, double min_radius, int width,
                    int height) {
  CameraPose out = now;
  out.focal_point = (box.lo + box.hi) * 0.5;
  const double radius = std::max(0.75 * glm::length(box.hi - box.lo), min_radius);  // 1.5·r
  double theta = glm::radians(now.view_angle_degrees);
  if (height > width) theta = 2 * std::atan(std::tan(theta / 2) * width / height);
  glm::dvec3 back = now.position - now.focal_point;
  back = glm::length(back) > 0 ? glm::normalize(back) : glm::dvec3(0, 0, 1);
  out.position = out.focal_point + back * (radius / std::sin(theta / 2));
  return out;
}

CameraPose resolve_camera(const Camera& camera, const Bounds& b, int width, int height,
                          const std::string& scene_file) {
  const std::string file = scene_file.empty() ? "command line" : scene_file;
  const glm::dvec3 u = unit(camera.view_up.value_or(glm::dvec3(0, 1, 0)));

  // The framing camera.
  const glm::dvec3 centre = (b.lo + b.hi) * 0.5, extent = b.hi - b.lo;
  const double diagonal2 = glm::dot(extent, extent);
  const double r = diagonal2 == 0 ? 0.5 : 0.5 * std::sqrt(diagonal2);
  double theta = glm::radians(camera.view_angle_degrees);
  if (height > width) theta = 2 * std::atan(std::tan(theta / 2) * width / height);
  const double distance = r / std::sin(theta / 2);
  glm::dvec3 front;
  if (glm::length(u - glm::dvec3(0, 0, 1)) <= 1e-6)
    front = {0, -1, 0};
  else if (glm::length(u + glm::dvec3(0, 0, 1)) <= 1e-6)
    front = {0, 1, 0};
  else
    front = unit(glm::dvec3(0, 0, 1) - u * u.z);
  const glm::dvec3 right = glm::cross(u, front);
  glm::dvec3 direction = front, framed_up = u;
  switch (camera.view) {
    case Camera::View::front: break;
    case Camera::View::back: direction = -front; break;
    case Camera::View::left: direction = -right; break;
    case Camera::View::right: direction = right; break;
    case Camera::View::top: direction = u, framed_up = -front; break;
    case Camera::View::bottom: direction = -u, framed_up = front; break;
    case Camera::View::iso: direction = unit(front + right + u); break;
  }

  CameraPose pose;
  pose.view_angle_degrees = camera.view_angle_degrees;
  pose.focal_point = camera.focal_point.value_or(centre);
  pose.position = camera.position.value_or(centre + direction * distance);
  // `view` is ignored where the position is given; top and bottom define their own view-up.
  pose.view_up = camera.position ? u : framed_up;

  const glm::dvec3 d = pose.focal_point - pose.position;
  if (!finite(pose.position) || !finite(d))
    throw InputError(file, "camera.position",
                     "the camera is too far from its focal point for double precision");
  if (d == glm::dvec3(0))
    throw InputError(file, camera.position ? "camera.position" : "camera.focal_point",
                     "the camera position is at the focal point (expected two points apart)");
  if (view_up_parallel(d, pose.view_up))
    throw InputError(file, "camera.view_up",
                     "view_up is parallel to the view direction (expected a direction across it)");

  // Azimuth, elevation, zoom, in that order.
  glm::dvec3 offset = pose.position - pose.focal_point;
  if (camera.azimuth_degrees != 0) offset = rotated(offset, pose.view_up, camera.azimuth_degrees);
  if (camera.elevation_degrees != 0) {
    const glm::dvec3 back = unit(offset);
    const glm::dvec3 up = unit(pose.view_up - back * glm::dot(back, pose.view_up));
    const glm::dvec3 axis = glm::cross(back, up);  // minus the camera's right: positive is up
    offset = rotated(offset, axis, camera.elevation_degrees);
    pose.view_up = unit(rotated(up, axis, camera.elevation_degrees));
  }
  pose.position = pose.focal_point + offset / camera.zoom;
  const glm::dvec3 reach = glm::abs(pose.position);
  if (!(std::max({reach.x, reach.y, reach.z}) <= kMaxCameraCoordinate))
    throw InputError(file, camera.zoom < 1 ? "camera.zoom" : "camera.position",
                     "the camera would be beyond 1e30 of the origin (rendering is single "
                     "precision)");
  return pose;
}

bool parse_up(const std::string& text, glm::dvec3& up) {
  std::string t = text;
  if (t.size() == 1 || (t.size() == 2 && (t[0] == '+' || t[0] == '-'))) {
    const double sign = t[0] == '-' ? -1 : 1;
    const char axis = char(std::tolower(static_cast<unsigned char>(t.back())));
    if (axis < 'x' || axis > 'z') return false;
    up = glm::dvec3(0);
    up[axis - 'x'] = sign;
    return true;
  }
  glm::dvec3 v;
  const char* p = t.c_str();
  for (int i = 0; i < 3; ++i) {
    char* end = nullptr;
    if (*p == ' ' || *p == '\t' || *p == '\0') return false;  // strtod would skip white space
    v[i] = std::strtod(p, &end);
    if (end == p || !std::isfinite(v[i])) return false;
    p = end;
    if (i < 2 && *p++ != ',') return false;
  }
  if (*p != '\0' || v == glm::dvec3(0)) return false;
  up = v;
  return true;
}

std::string apply_camera_flags(const CameraFlags& flags, Camera& camera) {
  Camera c = camera;
  if (!flags.up.empty()) {
    glm::dvec3 u;
    if (!parse_up(flags.up, u))
      return "--up: expected +X, -X, +Y, -Y, +Z, -Z or x,y,z (not all zero), got '" + flags.up +
             "'";
    c.view_up = u;
  }
  if (!flags.view.empty() && !parse(flags.view, c.view))
    return "--view: expected front, back, left, right, top, bottom or iso, got '" + flags.view +
           "'";
  const std::pair<const char*, std::optional<double>> numbers[] = {
      {"--azimuth", flags.azimuth}, {"--elevation", flags.elevation}, {"--zoom", flags.zoom}};
  for (const auto& [name, v] : numbers)
    if (v && !std::isfinite(*v)) return std::string(name) + ": expected a finite number";
  if (flags.zoom && !(*flags.zoom > 0)) return "--zoom: expected a number > 0";
  if (flags.azimuth) c.azimuth_degrees = *flags.azimuth;
  if (flags.elevation) c.elevation_degrees = *flags.elevation;
  if (flags.zoom) c.zoom = *flags.zoom;
  camera = c;
  return "";
}

const char* to_string(Camera::View v) {
  return kViewNames[int(v)];
}

bool parse(const std::string& s, Camera::View& v) {
  for (int i = 0; i < 7; ++i)
    if (s == kViewNames[i]) {
      v = Camera::View(i);
      return true;
    }
  return false;
}

}  // namespace meshlit
