// The camera resolved from a scene (lighting/camera.hpp): each expectation is worked out by
// hand from the contract's `camera` rows for a box of known bounds.

#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include <glm/geometric.hpp>
#include <vtkCamera.h>
#include <vtkNew.h>

#include "lighting/camera.hpp"
#include "lighting/scene_json.hpp"
#include "meshio/errors.hpp"

using namespace meshlit;

namespace {

// A cube of side 2 centred at (1, 2, 3): r = sqrt(3), framing distance r / sin(15 deg).
const Bounds kBox{{0, 1, 2}, {2, 3, 4}};
const glm::dvec3 kCentre{1, 2, 3};
const double kDistance = std::sqrt(3.0) / std::sin(15 * 3.14159265358979323846 / 180);

CameraPose pose_of(const std::string& camera_json, int w = 800, int h = 600) {
  const Scene s = parse_scene("{\"camera\": " + camera_json + "}", "cam.json");
  return resolve_camera(s.camera, kBox, w, h, s.file);
}

void expect_near(const glm::dvec3& got, const glm::dvec3& want, const char* what) {
  EXPECT_LT(glm::length(got - want), 1e-9) << what << ": (" << got.x << ", " << got.y << ", "
                                           << got.z << ") want (" << want.x << ", " << want.y
                                           << ", " << want.z << ")";
}

struct ViewCase {
  const char* name;
  const char* camera;
  glm::dvec3 direction;  // unit, from the focal point to the eye
  glm::dvec3 up;
};

const ViewCase kViews[] = {
    {"defaultIsFront", "{}", {0, 0, 1}, {0, 1, 0}},
    {"back", R"({"view": "back"})", {0, 0, -1}, {0, 1, 0}},
    {"right", R"({"view": "right"})", {1, 0, 0}, {0, 1, 0}},  // R = u x F = y x z
    {"left", R"({"view": "left"})", {-1, 0, 0}, {0, 1, 0}},
    {"top", R"({"view": "top"})", {0, 1, 0}, {0, 0, -1}},
    {"bottom", R"({"view": "bottom"})", {0, -1, 0}, {0, 0, 1}},
    // F + R + u; the image's up is u less its part along that: (0,1,0) - (1,1,1)/3.
    {"iso", R"({"view": "iso"})", glm::normalize(glm::dvec3(1, 1, 1)),
     glm::normalize(glm::dvec3(-1, 2, -1))},
    {"zUpFront", R"({"view_up": [0, 0, 1]})", {0, -1, 0}, {0, 0, 1}},  // looks along +y
    {"zUpRight", R"({"view_up": [0, 0, 1], "view": "right"})", {1, 0, 0}, {0, 0, 1}},
    // Within 1e-6 of +z is +z's case (front -y); just past it, the part of +z across u.
    {"zUpWithin1e6", R"({"view_up": [5e-7, 0, 1]})", {0, -1, 0},
     glm::normalize(glm::dvec3(5e-7, 0, 1))},
    {"zUpJustPast1e6", R"({"view_up": [2e-6, 0, 1]})", glm::normalize(glm::dvec3(-1, 0, 2e-6)),
     glm::normalize(glm::dvec3(2e-6, 0, 1))},
    {"zDownFront", R"({"view_up": [0, 0, -2]})", {0, 1, 0}, {0, 0, -1}},
    {"zUpTop", R"({"view_up": [0, 0, 1], "view": "top"})", {0, 0, 1}, {0, 1, 0}},
    {"xUpFront", R"({"view_up": [1, 0, 0]})", {0, 0, 1}, {1, 0, 0}},
    {"tiltedUpFront", R"({"view_up": [0, 1, 1]})",
     glm::normalize(glm::dvec3(0, -0.5, 0.5)), glm::normalize(glm::dvec3(0, 1, 1))},
    // Azimuth 90 from the front moves the camera to its right; elevation 90 to the top.
    {"azimuth90", R"({"azimuth": 90})", {1, 0, 0}, {0, 1, 0}},
    {"azimuthMinus90", R"({"azimuth": -90})", {-1, 0, 0}, {0, 1, 0}},
    {"elevation90", R"({"elevation": 90})", {0, 1, 0}, {0, 0, -1}},
    {"elevationMinus45", R"({"elevation": -45})", glm::normalize(glm::dvec3(0, -1, 1)),
     glm::normalize(glm::dvec3(0, 1, 1))},
    {"azimuthThenElevation", R"({"azimuth": 90, "elevation": 90})", {0, 1, 0}, {-1, 0, 0}},
};

class StandardView : public ::testing::TestWithParam<ViewCase> {};

}  // namespace

TEST_P(StandardView, framesTheBoxFromTheNamedSide) {
  const CameraPose p = pose_of(GetParam().camera);
  expect_near(p.focal_point, kCentre, "focal point");
  expect_near(p.position, kCentre + kDistance * GetParam().direction, "position");
  // The view-up as the image shows it: its part perpendicular to the view direction.
  const glm::dvec3 d = glm::normalize(p.position - p.focal_point);
  const glm::dvec3 up = glm::normalize(p.view_up - d * glm::dot(d, p.view_up));
  expect_near(up, GetParam().up, "view-up");
}

INSTANTIATE_TEST_SUITE_P(Cases, StandardView, ::testing::ValuesIn(kViews),
                         [](const ::testing::TestParamInfo<ViewCase>& i) {
                           return std::string(i.param.name);
                         });

TEST(CameraFraming, viewAngleSetsTheDistance) {
  const CameraPose p = pose_of(R"({"view_angle": 60})");
  EXPECT_NEAR(glm::length(p.position - kCentre), std::sqrt(3.0) / 0.5, 1e-12);
  EXPECT_EQ(p.view_angle_degrees, 60);
}

TEST(CameraFraming, portraitFramesByTheHorizontalAngle) {
  // 300 x 600 at 40 degrees: horizontal angle 2 atan(tan(20 deg) / 2).
  const CameraPose p = pose_of(R"({"view_angle": 40})", 300, 600);
  const double h = 2 * std::atan(std::tan(20 * 3.14159265358979323846 / 180) / 2);
  EXPECT_NEAR(glm::length(p.position - kCentre), std::sqrt(3.0) / std::sin(h / 2), 1e-9);
  EXPECT_EQ(p.view_angle_degrees, 40);  // the camera's own angle stays vertical
}

TEST(CameraFraming, zoomDividesTheDistanceLast) {
  const CameraPose p = pose_of(R"({"zoom": 4, "azimuth": 30})");
  EXPECT_NEAR(glm::length(p.position - kCentre), kDistance / 4, 1e-9);
}

TEST(CameraFraming, givenFieldsReplaceTheFramedOnes) {
  const CameraPose p = pose_of(R"({"focal_point": [0, 0, 0], "view": "top"})");
  expect_near(p.focal_point, {0, 0, 0}, "focal point");
  expect_near(p.position, kCentre + kDistance * glm::dvec3(0, 1, 0), "framed position");
  const CameraPose q = pose_of(R"({"position": [0, 0, 9], "view": "top"})");  // view ignored
  expect_near(q.position, {0, 0, 9}, "position");
  expect_near(q.focal_point, kCentre, "focal point");
  expect_near(q.view_up, {0, 1, 0}, "view-up");
}

TEST(CameraFraming, aPointMeshIsFramedAtHalfAUnit) {
  const Scene s = parse_scene("{}", "p.json");
  const CameraPose p = resolve_camera(s.camera, Bounds{{1, 1, 1}, {1, 1, 1}}, 800, 600, s.file);
  EXPECT_NEAR(glm::length(p.position - glm::dvec3(1)), 0.5 / std::sin(15 * 3.14159265358979323846 / 180), 1e-12);
}

// The contract's elevation is VTK's: `Elevation`, then `OrthogonalizeViewUp`. vtkCamera (the
// peer the contract names, not meshlit's code) is the oracle: from each camera meshlit resolves
// without the elevation, VTK's turn must land where meshlit's own does, past 90 degrees too (at
// 180 the view is upside down: VTK 9.1 orthogonalizes against the up it turned with the camera)
// and from an iso view, whose up is not perpendicular to the line of sight.
TEST(CameraFraming, elevationIsVtksElevationThenOrthogonalizedViewUp) {
  const char* cameras[] = {R"({"view": "front")", R"({"view": "iso")",
                           R"({"view": "top", "azimuth": 25)",
                           R"({"view_up": [0, 0, 1], "view": "iso", "azimuth": -40)",
                           R"({"position": [3, -2, 9], "view_up": [0.3, 1, 0.2])"};
  for (const char* camera : cameras)
    for (double elevation : {20.0, 70.0, 120.0, 180.0, -135.0}) {
      const std::string tail = ", \"elevation\": " + std::to_string(elevation) + "}";
      SCOPED_TRACE(std::string(camera) + tail);
      const CameraPose before = pose_of(std::string(camera) + "}");
      const CameraPose after = pose_of(std::string(camera) + tail);
      vtkNew<vtkCamera> vtk;
      vtk->SetFocalPoint(before.focal_point.x, before.focal_point.y, before.focal_point.z);
      vtk->SetPosition(before.position.x, before.position.y, before.position.z);
      vtk->SetViewUp(before.view_up.x, before.view_up.y, before.view_up.z);
      vtk->Elevation(elevation);
      vtk->OrthogonalizeViewUp();
      glm::dvec3 position, up;
      vtk->GetPosition(&position.x);
      vtk->GetViewUp(&up.x);
      const double scale = glm::length(before.position - before.focal_point);
      EXPECT_LT(glm::length(after.position - position), 1e-12 * scale) << "position";
      expect_near(glm::normalize(after.view_up), up, "view-up");
    }
}

TEST(CameraErrors, viewUpAlongTheViewNamesTheSceneFileAndPath) {
  try {
    pose_of(R"({"position": [1, 9, 3]})");  // straight above the centre, up +y
    FAIL() << "accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "cam.json");
    EXPECT_EQ(e.place(), "camera.view_up");
  }
}

TEST(CameraErrors, positionAtTheFramedFocalPoint) {
  try {
    pose_of(R"({"position": [1, 2, 3]})");
    FAIL() << "accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.place(), "camera.position");
  }
}

TEST(CameraErrors, cameraTooFarForDouble) {
  try {
    pose_of(R"({"position": [1e308, 0, 0], "focal_point": [-1e308, 0, 0]})");
    FAIL() << "accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.place(), "camera.position");
  }
}

TEST(CameraErrors, aZoomThatPutsTheCameraBeyondSinglePrecision) {
  try {
    pose_of(R"({"zoom": 1e-30})");
    FAIL() << "accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.place(), "camera.zoom");
  }
}

TEST(CameraFlags, upAxesAndVectors) {
  const std::pair<const char*, glm::dvec3> good[] = {
      {"+Z", {0, 0, 1}}, {"-y", {0, -1, 0}}, {"X", {1, 0, 0}}, {"0,0.5,2", {0, 0.5, 2}}};
  for (const auto& [text, want] : good) {
    glm::dvec3 u;
    EXPECT_TRUE(parse_up(text, u)) << text;
    EXPECT_EQ(u, want) << text;
  }
  for (const char* bad : {"", "+W", "++Z", "0,0,0", "1,2", "1,2,3,", " 1,2,3", "nan,0,1",
                          "1,inf,0", "z up"}) {
    glm::dvec3 u;
    EXPECT_FALSE(parse_up(bad, u)) << "'" << bad << "'";
  }
}

TEST(CameraFlags, flagsGoOverTheScene) {
  Camera c;
  CameraFlags f;
  f.up = "+Z";
  f.view = "iso";
  f.azimuth = 10;
  f.zoom = 2;
  EXPECT_EQ(apply_camera_flags(f, c), "");
  EXPECT_EQ(*c.view_up, glm::dvec3(0, 0, 1));
  EXPECT_EQ(c.view, Camera::View::iso);
  EXPECT_EQ(c.azimuth_degrees, 10);
  EXPECT_EQ(c.elevation_degrees, 0);
  EXPECT_EQ(c.zoom, 2);
  CameraFlags bad;
  bad.zoom = 0;
  EXPECT_NE(apply_camera_flags(bad, c).find("--zoom"), std::string::npos);
  EXPECT_EQ(c.zoom, 2) << "a refused flag changes nothing";
  bad.zoom.reset();
  bad.elevation = std::nan("");
  EXPECT_NE(apply_camera_flags(bad, c).find("--elevation"), std::string::npos);
  bad.elevation.reset();
  bad.view = "side";
  EXPECT_NE(apply_camera_flags(bad, c).find("--view"), std::string::npos);
}
