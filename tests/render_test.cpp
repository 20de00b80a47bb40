// GPU images through OSMesa against the CPU reference (lighting/model.hpp), pixel by pixel,
// on surfaces whose every pixel's position and normal can be computed exactly: a plane (any
// transform), and the centre of a sphere. Metric: the largest difference of any RGB channel,
// in 8-bit units, over the pixels checked; threshold 2 (float shading against double). A failing
// check writes the render, the prediction and their difference as PNGs into the test's folder.

#include <cmath>
#include <cstdio>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <vtkCamera.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPNGReader.h>
#include <vtkPNGWriter.h>
#include <vtkPointData.h>
#include <vtkRenderer.h>
#include <vtkUnsignedCharArray.h>
#include <vtkWindowToImageFilter.h>
#include <glm/geometric.hpp>
#include <glm/matrix.hpp>
#include <glm/trigonometric.hpp>

#include "app/offscreen.hpp"
#include "contract.hpp"
#include "offscreen_render.hpp"
#include "image_compare.hpp"
#include "lighting/model.hpp"
#include "lighting/scene_json.hpp"
#include "lighting/vtk_scene.hpp"
#include "meshio/generators.hpp"
#include "meshio/read.hpp"
#include "meshio/write.hpp"

using namespace meshlit;

namespace {

struct Image {
  int w = 0, h = 0;
  std::vector<unsigned char> rgb;  // rows from the bottom, as VTK reads them
  glm::ivec3 at(int x, int y) const {
    const std::size_t i = 3 * (std::size_t(y) * std::size_t(w) + std::size_t(x));
    return {rgb[i], rgb[i + 1], rgb[i + 2]};
  }
};

struct Render {
  Image image;
  int builds = 0;
};

Render render(const LoadedMesh& mesh, const Scene& scene) {
  test::Rendered out = test::render_offscreen(mesh, scene);
  Render r;
  r.image.w = scene.width;
  r.image.h = scene.height;
  r.image.rgb = std::move(out.rgb);
  r.builds = out.program_builds;
  return r;
}

std::vector<contract::V3> mesh_points(const LoadedMesh& m) {
  return test::points_of(m.mesh);
}

void write_png(const std::string& path, const Image& im) {
  test::write_rgb_png(path, im.rgb, im.w, im.h);
}

// A square grid in the plane z = 0, [-1, 1]^2, facing +z.
LoadedMesh plane(int n = 16) {
  std::vector<std::array<double, 3>> p;
  std::vector<std::vector<int>> f;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) p.push_back({-1 + 2.0 * i / n, -1 + 2.0 * j / n, 0});
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const int a = j * (n + 1) + i;
      f.push_back({a, a + 1, a + n + 2, a + n + 1});
    }
  return mesh_from_polygons(p, f, "plane");
}

// Renders the plane and compares every 3rd pixel it covers (away from its edge) with the
// reference evaluated at that pixel's exact point of the plane. Returns the metric.
int plane_error(const std::string& name, const Scene& scene) {
  const LoadedMesh mesh = plane();
  const Render r = render(mesh, scene);
  // The camera, matrices and lights from the scene by the contract (contract.hpp), not from
  // what meshlit handed VTK.
  const glm::dmat4 model = contract::model(scene.transform);
  const contract::Camera cam = contract::camera(scene, mesh_points(mesh));
  const glm::dmat4 view = contract::view(cam);
  const glm::dvec3 p0 = glm::dvec3(model * glm::dvec4(0, 0, 0, 1));
  const glm::dvec3 nw =
      contract::unit(glm::transpose(glm::inverse(glm::dmat3(model))) * glm::dvec3(0, 0, 1));
  const glm::dmat4 inv_model = glm::inverse(model);
  const std::vector<EyeLight> lights = contract::eye_lights(scene.lights, view, model);
  const Material front = resolve(Material{}, scene.material),
                 back = resolve(front, scene.back_material);
  // Camera basis: w back from the focal point, u right, v up.
  const glm::dvec3 w = glm::normalize(cam.eye - cam.focal),
                   u = glm::normalize(glm::cross(cam.up, w)), v = glm::cross(w, u);
  const double t = std::tan(glm::radians(cam.angle) / 2),
               aspect = double(scene.width) / scene.height;
  Image predicted = r.image, diff = r.image;
  int worst = 0, checked = 0;
  for (int y = 1; y < scene.height; y += 3)
    for (int x = 1; x < scene.width; x += 3) {
      const double sx = (2 * (x + 0.5) / scene.width - 1) * t * aspect,
                   sy = (2 * (y + 0.5) / scene.height - 1) * t;
      const glm::dvec3 dir = -w + sx * u + sy * v;
      const double denom = glm::dot(nw, dir);
      if (std::abs(denom) < 1e-9) continue;
      const glm::dvec3 pw = cam.eye + dir * (glm::dot(nw, p0 - cam.eye) / denom);
      const glm::dvec3 pm = glm::dvec3(inv_model * glm::dvec4(pw, 1));
      if (std::abs(pm.x) > 0.97 || std::abs(pm.y) > 0.97) continue;  // off the plane, or its edge
      const glm::dvec3 pe = glm::dvec3(view * glm::dvec4(pw, 1));
      glm::dvec3 ne = contract::unit(glm::dmat3(view) * nw);
      // Facing: the plane's front is its +z side (counter-clockwise from there).
      // Screen winding flips with a mirror and the contract swaps it back: with the normal
      // taken through the inverse transpose, facing is just its side towards the eye.
      const bool front_facing = glm::dot(ne, -pe) > 0;
      const bool use_back = scene.two_sided && !front_facing;
      const Shade s = shade(pe, use_back ? -ne : ne, use_back ? back : front, scene.global_ambient,
                            lights, scene.specular);
      const std::size_t i = 3 * (std::size_t(y) * std::size_t(scene.width) + std::size_t(x));
      for (int k = 0; k < 3; ++k) {
        const int want = int(std::lround(s.colour[k] * 255));
        const int got = r.image.rgb[i + std::size_t(k)];
        predicted.rgb[i + std::size_t(k)] = static_cast<unsigned char>(want);
        const int d = std::abs(want - got);
        diff.rgb[i + std::size_t(k)] = static_cast<unsigned char>(std::min(255, d * 40));
        worst = std::max(worst, d);
      }
      ++checked;
    }
  EXPECT_GT(checked, 100) << name << ": the plane is not in view";
  if (worst > 2) {
    const std::string dir = ::testing::TempDir();
    write_png(dir + name + "-render.png", r.image);
    write_png(dir + name + "-predicted.png", predicted);
    write_png(dir + name + "-diff.png", diff);
    ADD_FAILURE() << name << ": max channel difference " << worst << "/255 over " << checked
                  << " pixels; images in " << dir << name << "-{render,predicted,diff}.png";
  }
  return worst;
}

Scene with(const std::string& extra_json) {
  // The base scene with some fields replaced (a key given twice is an error, so the fields are
  // merged as JSON), then read as one scene so that every field is validated.
  nlohmann::json scene = nlohmann::json::parse(R"({"size": [160, 120], "shading": "phong",
      "camera": {"position": [0, 0, 5], "focal_point": [0, 0, 0], "view_up": [0, 1, 0]}})");
  const nlohmann::json extra = nlohmann::json::parse("{" + extra_json + "}");
  for (auto& [key, value] : extra.items()) scene[key] = value;
  return parse_scene(scene.dump(), "test scene");
}

}  // namespace

struct PlaneCase {
  const char* name;
  const char* json;  // fields over the base scene
};

const PlaneCase kPlaneCases[] = {
    {"headlightOnPlane",
     R"("material": {"diffuse": [0.8, 0.6, 0.4, 1], "specular": [0.5, 0.5, 0.5, 1], "shininess": 30})"},
    {"pointLightNear",
     R"("lights": [{"position": [0.3, 0.2, 1.2, 1]}], "material": {"specular": [1, 1, 1, 1], "shininess": 40})"},
    {"pointLightAttenuated", R"("lights": [{"position": [0, 0, 1, 1], "attenuation": [0, 0, 1]}])"},
    {"spotInsideAndOutsideCone",
     R"("lights": [{"position": [0, 0, 2, 1], "spot": {"direction": [0.2, 0, -1], "cutoff": 20, "exponent": 8}}], "global_ambient": [0.1, 0.1, 0.1, 1])"},
    {"phongHighlight",
     R"("specular": "phong", "lights": [{"position": [0.5, 0.5, 2, 1]}], "material": {"specular": [1, 1, 1, 1], "shininess": 20})"},
    {"redLightRedAmbient",
     R"("lights": [{"position": [1, 1, 3, 0], "ambient": [0.3, 0, 0, 1], "diffuse": [1, 0, 0, 1]}], "material": {"ambient": [1, 1, 1, 1]})"},
    {"emissiveOnly",
     R"("lights": [], "global_ambient": [0, 0, 0, 1], "material": {"emissive": [0.2, 0.5, 0.7, 1]})"},
    {"cameraLightOffAxis", R"("lights": [{"position": [2, 0, 3, 1], "frame": "camera"}])"},
    {"objectLightTilted",
     R"("transform": [{"rotate": [35, 1, 0.3, 0]}], "lights": [{"position": [0, 0, 2, 1], "frame": "object"}], "material": {"specular": [0.6, 0.6, 0.6, 1], "shininess": 15})"},
    {"nonUniformScale",
     R"("transform": [{"rotate": [40, 0, 1, 0]}, {"scale": [0.5, 1, 1]}, {"rotate": [-30, 0, 1, 0]}], "lights": [{"position": [0, 0, 1, 0]}])"},
    {"backFaceOneSided",
     R"("transform": [{"rotate": [180, 0, 1, 0]}], "lights": [{"position": [0, 0, 1, 0], "ambient": [0.2, 0.2, 0.2, 1]}])"},
    {"backFaceTwoSided",
     R"("two_sided": true, "transform": [{"rotate": [160, 0, 1, 0]}], "lights": [{"position": [0, 0, 1, 0]}], "back_material": {"diffuse": [0.2, 0.3, 1, 1]})"},
    {"mirroredTwoSided",
     R"("two_sided": true, "transform": [{"scale": [-1, 1, 1]}], "lights": [{"position": [0.3, 0, 1, 0]}], "back_material": {"diffuse": [0, 1, 0, 1]})"},
    // Hard cases, in images: every pixel against the reference, and so no NaN anywhere.
    {"lightOppositeTheEye",
     R"("transform": [{"rotate": [180, 0, 1, 0]}], "lights": [{"position": [0, 0, -1, 0], "frame": "camera"}], "material": {"specular": [1, 1, 1, 1], "shininess": 5})"},
    {"shininessZeroFullHighlight",
     R"("lights": [{"position": [0.5, 0.2, 1.5, 1]}], "material": {"specular": [0.5, 0.5, 0.5, 1], "shininess": 0})"},
    {"shininessTenThousand",
     R"("lights": [{"position": [0.1, 0.1, 1, 0]}], "material": {"specular": [1, 1, 1, 1], "shininess": 10000})"},
    {"spotCutoffNinety",
     R"("lights": [{"position": [0.2, 0, 0.5, 1], "spot": {"direction": [1, 0, -0.2], "cutoff": 90}}])"},
    {"spotCutoffZero",
     R"("global_ambient": [0.3, 0.3, 0.3, 1], "lights": [{"position": [0, 0, 1, 1], "spot": {"direction": [0.3, 0.1, -1], "cutoff": 0}}])"},
    {"pointLightOnTheSurface",
     R"("lights": [{"position": [0.1, -0.2, 0, 1], "attenuation": [0, 0, 1]}])"},
    {"lightAtInfinityIgnoresAttenuation",
     R"("lights": [{"position": [0.2, 0.3, 1, 0], "attenuation": [0, 0, 100]}])"},
    {"shininessBeyondFloat",
     R"("lights": [{"position": [0.1, 0.1, 1, 0]}], "material": {"specular": [1, 1, 1, 1], "shininess": 1e300})"},
    // Directions near double's largest, in the frame of an object scaled by 2 (so that M·d
    // overflows): only their direction may reach the GPU, never inf or NaN.
    {"directionsNearDoublesLargest",
     R"("transform": [{"scale": [2, 2, 2]}], "lights": [{"position": [1e308, 5e307, 1.5e308, 0], "frame": "object"}, {"position": [0, 0.1, 1, 1], "frame": "object", "spot": {"direction": [1e307, -1e307, -1.7e308], "cutoff": 30, "exponent": 2}}])"},
    // Colours and coefficients beyond float's range (docs/scene-format.md): the products are
    // formed in double, so 0 * 1e39 is 0 and 1e-39 * 1e39 is 1, never NaN.
    {"diffuseBeyondFloatOverAZeroChannel",
     R"("lights": [{"position": [0.2, 0.1, 1, 0], "diffuse": [1e39, 1e39, 1e39, 1]}], "material": {"diffuse": [0, 1, 0.5, 1]})"},
    {"globalAmbientBeyondFloat",
     R"("lights": [], "global_ambient": [1e39, 1e39, 0, 1], "material": {"ambient": [0, 1e-39, 0.5, 1]})"},
    {"ambientAndSpecularBeyondFloat",
     R"("lights": [{"position": [0.3, 0.2, 1, 0], "ambient": [1e39, 0, 1e-39, 1], "specular": [3e38, 3e38, 3e38, 1]}], "global_ambient": [0, 0, 0, 1], "material": {"ambient": [0, 0.5, 1, 1], "specular": [0, 1e-38, 1, 1], "shininess": 30})"},
    {"attenuationBeyondFloatWithItsLight",
     R"("lights": [{"position": [0.2, 0.1, 1, 1], "attenuation": [1e40, 0, 0], "diffuse": [1e39, 5e39, 2e38, 1]}])"},
    // Products beyond float where n.l <= 0 (max(n.l, 0) * inf was NaN), beside a plain light.
    {"lightBeyondFloatFromBehind",
     R"("lights": [{"position": [0, 0, -1, 0], "diffuse": [1e39, 1e39, 1e39, 1], "specular": [1e39, 1e39, 1e39, 1]}, {"position": [0.3, 0.2, 1, 0], "diffuse": [0.5, 0.4, 0.3, 1]}], "material": {"specular": [1, 1, 1, 1], "shininess": 10})"},
    {"quadraticAttenuationBeyondFloat",
     R"("lights": [{"position": [0.2, 0.1, 1.5, 1], "attenuation": [0, 0, 1e39], "diffuse": [1e39, 5e38, 2e38, 1]}])"},
    {"spotExponentBeyondFloat",
     R"("global_ambient": [0.3, 0.3, 0.3, 1], "lights": [{"position": [0, 0, 1, 1], "spot": {"direction": [0, 0, -1], "cutoff": 90, "exponent": 1e39}}])"},
    {"attenuationTiny",
     R"("lights": [{"position": [0.3, 0.2, 1, 1], "attenuation": [1e-300, 0, 0]}])"},
    {"spotCutoffNearlyNinety",
     R"("lights": [{"position": [0, 0, 1, 1], "spot": {"direction": [0.4, 0, -1], "cutoff": 89.9999, "exponent": 1}}])"},
    {"twoLightsSpotAndPoint",
     R"("lights": [{"position": [0, 0, 2, 1], "spot": {"direction": [0, 0, -1], "cutoff": 30, "exponent": 2}}, {"position": [-1, 1, 1, 1], "diffuse": [0, 0.5, 1, 1], "attenuation": [1, 0.5, 0]}])"},
};

class PlaneImage : public ::testing::TestWithParam<PlaneCase> {};

TEST_P(PlaneImage, matchesTheReferenceAtEveryPixel) {
  plane_error(GetParam().name, with(GetParam().json));
}

INSTANTIATE_TEST_SUITE_P(Cases, PlaneImage, ::testing::ValuesIn(kPlaneCases),
                         [](const ::testing::TestParamInfo<PlaneCase>& i) {
                           return std::string(i.param.name);
                         });

// The cone's edge on the GPU. A camera-frame point light on the plane itself (eye z = -5, as
// every point of the plane facing the camera at distance 5), its spot pointing along -z with a
// 90-degree cutoff: for every point of the plane l . s is exactly 0, the edge of the cone, which
// the contract lights. n . l is 0 there too, so what the light gives is its ambient term alone.
// Predicted from the equation: e + a_m A + a_m a_i = 0.2 * 0.2 + 0.2 * 0.5 = 0.14 -> 36 of 255
// (10 if the edge were dark). Metric: every pixel away from the plane's edge within 1.
TEST(SpotEdge, pointOnTheConeEdgeIsLitOnTheGpu) {
  const Scene s = with(
      R"("shading": "phong", "lights": [{"position": [0, 0, -5, 1], "frame": "camera",
          "ambient": [0.5, 0.5, 0.5, 1], "diffuse": [1, 1, 1, 1], "specular": [1, 1, 1, 1],
          "spot": {"direction": [0, 0, -1], "cutoff": 90}}])");
  const Render r = render(plane(), s);
  const int want = int(std::lround(255 * (0.2 * 0.2 + 0.2 * 0.5)));
  int checked = 0, worst = 0;
  for (int y = 50; y < 70; ++y)
    for (int x = 65; x < 95; ++x) {
      if (std::abs(x - 80) < 2 && std::abs(y - 60) < 2) continue;  // the light's own point
      const glm::ivec3 got = r.image.at(x, y);
      for (int k = 0; k < 3; ++k) worst = std::max(worst, std::abs(got[k] - want));
      ++checked;
    }
  EXPECT_LE(worst, 1) << "on the cone's edge: want " << want << " in every channel";
  EXPECT_GT(checked, 500);
}

TEST(SphereImage, directionalLightAtTheCentre) {
  ExactSurface e = make_surface({Surface::sphere, 5, false, 1});
  const LoadedMesh sphere = as_loaded(std::move(e.mesh), "sphere");
  for (const char* shading : {"gouraud", "phong"}) {
    SCOPED_TRACE(shading);
    const Scene s = with(
        std::string(R"("shading": ")") + shading +
        R"(", "lights": [{"position": [0, 0, 1, 0]}], "material": {"diffuse": [0.8, 0.6, 0.4, 1], "specular": [0.3, 0.3, 0.3, 1], "shininess": 10})");
    const Render r = render(sphere, s);
    // The centre pixel sees the point (0, 0, 1) with normal +z, 4 from the eye.
    const Shade want =
        shade({0, 0, -4}, {0, 0, 1}, resolve(Material{}, s.material), s.global_ambient,
              contract::eye_lights(s.lights, contract::view(contract::camera(s, mesh_points(sphere))),
                                   glm::dmat4(1)),
              s.specular);
    const glm::ivec3 got = r.image.at(80, 60);
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(got[k], want.colour[k] * 255, 2.0) << "channel " << k;
  }
}

TEST(FlatImage, everyFaceHasOneColour) {
  // A coarse sphere, flat: the pixels of a face agree exactly, so there are no more colours
  // than faces; and Gouraud on the same mesh has many more.
  ExactSurface e = make_surface({Surface::sphere, 1, false, 1});
  const LoadedMesh sphere = as_loaded(std::move(e.mesh), "sphere");
  auto colours = [&](const char* shading) {
    const Render r = render(sphere, with(std::string(R"("shading": ")") + shading +
                                         R"(", "lights": [{"position": [1, 2, 3, 1]}])"));
    std::vector<int> seen;
    for (int y = 0; y < r.image.h; ++y)
      for (int x = 0; x < r.image.w; ++x) {
        const glm::ivec3 c = r.image.at(x, y);
        seen.push_back(c.r << 16 | c.g << 8 | c.b);
      }
    std::sort(seen.begin(), seen.end());
    return std::size_t(std::unique(seen.begin(), seen.end()) - seen.begin());
  };
  const std::size_t flat = colours("flat"), gouraud = colours("gouraud");
  EXPECT_LE(flat, 80u + 1);  // 80 faces and the background
  EXPECT_GT(gouraud, 2 * flat);
}

// ---------------------------------------------------------------- only what the scene uses

namespace {

struct Built {
  std::string vs, fs;
  std::vector<std::string> uniforms;
  int builds = 0;
};

// Renders once and returns the program as VTK compiled it and what stayed active.
Built build(const Scene& s, bool specialize = true) {
  OffscreenContext context(s.width, s.height);
  vtkGenericOpenGLRenderWindow* window = context.window();
  SceneView view;
  window->AddRenderer(view.renderer());
  const Material front = resolve(Material{}, s.material), back = resolve(front, s.back_material);
  view.set_mesh(plane(2), s);
  view.set_scene(s, front, back, specialize);
  window->Render();
  return {view.vertex_source(), view.fragment_source(), view.active_uniforms(),
          view.stats().program_builds};
}
bool has(const std::vector<std::string>& v, const std::string& x) {
  return std::find(v.begin(), v.end(), x) != v.end();
}
bool contains(const std::string& s, const std::string& x) {
  return s.find(x) != std::string::npos;
}

}  // namespace

TEST(ShaderSource, directionalMattePhongHoldsNoSpotAttenuationOrSpecular) {
  const Built b =
      build(with(R"("lights": [{"position": [0, 0, 1, 0], "specular": [0, 0, 0, 1]}])"));
  const std::string all = b.vs + b.fs;
  for (const char* absent :
       {"meshlitSpot(", "meshlitAttenuation(", "meshlitSpecular(", "meshlitPointLight(", "Emissive",
        "meshlitShadeBack"})
    EXPECT_FALSE(contains(all, absent)) << absent;
  // One-sided Phong still asks whether M mirrors: its fold fallback's face normal follows it.
  EXPECT_TRUE(contains(b.fs, "meshlitMirrored"));
  EXPECT_TRUE(contains(b.fs, "meshlitShadeFront"));  // Phong: lit in the fragment shader
  EXPECT_FALSE(contains(b.vs, "meshlitShadeFront"));
  for (const char* gone : {"meshlitSpotCosCutoff", "meshlitLightAttenuation",
                           "meshlitFrontLightSpecular", "meshlitFrontEmissive"})
    EXPECT_FALSE(has(b.uniforms, gone)) << gone;
  EXPECT_TRUE(has(b.uniforms, "meshlitLightPosition"));
  EXPECT_TRUE(has(b.uniforms, "meshlitFrontLightDiffuse"));
}

TEST(ShaderSource, spotAttenuatedShinyTwoSidedGouraudHoldsThemAll) {
  const Built b = build(with(R"("shading": "gouraud", "two_sided": true, "specular": "phong",
      "lights": [{"position": [0, 0, 2, 1], "attenuation": [1, 0.1, 0.01], "spot": {"cutoff": 40}}],
      "material": {"specular": [1, 1, 1, 1], "shininess": 12, "emissive": [0.1, 0, 0, 1]})"));
  for (const char* present : {"meshlitSpot(", "meshlitAttenuation(", "meshlitSpecular(",
                              "meshlitPointLight(", "meshlitShadeBack", "2.0 * dot(l, n)"})
    EXPECT_TRUE(contains(b.vs, present)) << present;
  EXPECT_FALSE(contains(b.fs, "meshlitShadeFront"));  // Gouraud: the fragments only pick a colour
  for (const char* active : {"meshlitSpotCosCutoff", "meshlitSpotExponent", "meshlitSpotDirection",
                             "meshlitLightAttenuation", "meshlitFrontLightSpecular",
                             "meshlitFrontEmissive", "meshlitBackLightDiffuse", "meshlitMirrored"})
    EXPECT_TRUE(has(b.uniforms, active)) << active;
}

TEST(ShaderSource, blinnHasNoReflectionVectorAndLightCountIsAConstant) {
  const Built b = build(with(
      R"("lights": [{"position": [0, 0, 1, 0]}, {"position": [1, 0, 1, 0]}, {"position": [0, 1, 1, 0]}],
      "material": {"specular": [1, 1, 1, 1], "shininess": 5})"));
  EXPECT_FALSE(contains(b.fs, "2.0 * dot(l, n)"));
  EXPECT_TRUE(contains(b.fs, "l + v"));
  EXPECT_TRUE(contains(b.fs, "meshlitLightPosition[3]"));
  EXPECT_TRUE(contains(b.fs, "// light 2"));
}

TEST(ShaderSource, noSpecializeHoldsEveryTerm) {
  const Built b = build(with(R"("lights": [{"position": [0, 0, 1, 1]}])"), false);
  for (const char* present :
       {"meshlitSpot(", "meshlitAttenuation(", "meshlitSpecular(", "Emissive"})
    EXPECT_TRUE(contains(b.fs, present)) << present;
}

TEST(ShaderRebuild, uniformChangesDoNotRebuildStructureChangesDo) {
  Scene s = with(R"("lights": [{"position": [0, 0, 2, 1]}])");
  OffscreenContext context(s.width, s.height);
  vtkGenericOpenGLRenderWindow* window = context.window();
  SceneView view;
  window->AddRenderer(view.renderer());
  const Material m = resolve(Material{}, s.material);
  view.set_mesh(plane(2), s);
  view.set_scene(s, m, m, true);
  window->Render();
  ASSERT_EQ(view.stats().program_builds, 1);
  // Move the light, change its colour and the material's: values only.
  s.lights[0].position = {1, 1, 3, 1};
  s.lights[0].diffuse = {0.3, 0.9, 0.2, 1};
  Material m2 = m;
  m2.diffuse = {0.1, 0.2, 0.3, 1};
  view.set_scene(s, m2, m2, true);
  window->Render();
  EXPECT_EQ(view.stats().program_builds, 1);
  // Make it a spotlight: the structure changes, the program is rebuilt once.
  s.lights[0].spot = Spotlight{};
  view.set_scene(s, m2, m2, true);
  window->Render();
  window->Render();
  EXPECT_EQ(view.stats().program_builds, 2);
}

// ---------------------------------------------------------------- lighting in the application

TEST(CpuLighting, agreesWithShaderGouraudAndOnlyItUploadsColours) {
  ExactSurface e = make_surface({Surface::torus, 24, true, 2});
  const LoadedMesh torus = as_loaded(std::move(e.mesh), "torus");
  Scene s = with(R"("shading": "gouraud", "transform": [{"rotate": [60, 1, 0.2, 0]}],
      "lights": [{"position": [1, 2, 3, 1], "attenuation": [1, 0.05, 0]}, {"position": [-1, 0, 1, 0], "diffuse": [0.3, 0.3, 1, 1]}],
      "material": {"diffuse": [0.8, 0.5, 0.2, 1], "specular": [0.6, 0.6, 0.6, 1], "shininess": 25})");
  s.width = 200;
  s.height = 150;
  auto run = [&](bool cpu, bool& uploads) {
    OffscreenContext context(s.width, s.height);
    vtkGenericOpenGLRenderWindow* window = context.window();
    window->SetMultiSamples(0);
    SceneView view;
    window->AddRenderer(view.renderer());
    view.set_cpu_lighting(cpu);
    const Material m = resolve(Material{}, s.material);
    view.set_mesh(torus, s);
    view.set_scene(s, m, m, true);
    window->Render();
    uploads = view.uploads_vertex_colours();
    return read_rgb(window);
  };
  bool up_cpu = false, up_shader = true;
  const auto cpu = run(true, up_cpu), gpu = run(false, up_shader);
  EXPECT_TRUE(up_cpu);
  EXPECT_FALSE(up_shader);
  // Metric: over pixels both cover, with their 3x3 neighbourhood (the silhouette excluded), the
  // mean and the largest channel difference. Thresholds 0.5 and 2.
  const test::Difference d = test::interior_difference(cpu, gpu, s.width, s.height);
  ASSERT_GT(d.channels, 3000u);
  EXPECT_LE(d.mean, 0.5);
  EXPECT_LE(d.worst, 2);
}

// ---------------------------------------------------------------- golden images

// Every scene in data/scenes/, rendered at 200x150 without multisampling, against the baseline
// of the same name in tests/baselines/. Metric: the fraction of pixels whose largest channel
// difference exceeds 2/255; threshold 0.2 %, and no pixel off by more than 64/255. On failure
// the render and a difference image (x8) are written beside the test's temporary folder.
// Refresh, after review: MESHLIT_WRITE_CANDIDATES=1 build/tests/render_tests
// --gtest_filter='Golden*' writes tests/baselines/NAME.candidate.png with its metric; look at it,
// then rename it over NAME.png yourself. Never refresh a failing baseline to make it pass.
class Golden : public ::testing::TestWithParam<std::string> {};

TEST_P(Golden, matchesItsBaseline) {
  const std::string name = GetParam();
  const std::string scene_path = std::string(MESHLIT_SAMPLE_DATA) + "/scenes/" + name + ".json";
  Scene s = read_scene_file(scene_path);
  s.width = 200;
  s.height = 150;
  const LoadedMesh mesh = read_mesh_file(std::string(MESHLIT_SAMPLE_DATA) + "/scenes/" + s.mesh);
  const Render r = render(mesh, s);
  const std::string baseline = std::string(MESHLIT_BASELINES) + "/" + name + ".png";
  if (std::getenv("MESHLIT_WRITE_CANDIDATES")) {
    write_png(std::string(MESHLIT_BASELINES) + "/" + name + ".candidate.png", r.image);
    std::printf("candidate written for %s\n", name.c_str());
  }
  vtkNew<vtkPNGReader> reader;
  ASSERT_TRUE(reader->CanReadFile(baseline.c_str())) << "no baseline " << baseline;
  reader->SetFileName(baseline.c_str());
  reader->Update();
  vtkImageData* b = reader->GetOutput();
  ASSERT_EQ(b->GetDimensions()[0], s.width);
  ASSERT_EQ(b->GetDimensions()[1], s.height);
  ASSERT_EQ(b->GetNumberOfScalarComponents(), 3);
  const auto* want = static_cast<const unsigned char*>(b->GetScalarPointer());
  Image diff = r.image;
  std::size_t over = 0;
  int worst = 0;
  for (std::size_t p = 0; p < std::size_t(s.width * s.height); ++p) {
    int d = 0;
    for (int k = 0; k < 3; ++k)
      d = std::max(d, std::abs(int(want[3 * p + std::size_t(k)]) -
                               int(r.image.rgb[3 * p + std::size_t(k)])));
    worst = std::max(worst, d);
    if (d > 2) ++over;
    for (int k = 0; k < 3; ++k)
      diff.rgb[3 * p + std::size_t(k)] = static_cast<unsigned char>(std::min(255, 8 * d));
  }
  const double fraction = double(over) / double(s.width * s.height);
  if (fraction > 0.002 || worst > 64) {
    write_png(::testing::TempDir() + name + "-render.png", r.image);
    write_png(::testing::TempDir() + name + "-diff.png", diff);
    ADD_FAILURE() << name << ": " << 100 * fraction
                  << " % of pixels off by more than 2/255 (largest " << worst
                  << "); render and diff in " << ::testing::TempDir();
  }
}

INSTANTIATE_TEST_SUITE_P(Scenes, Golden,
                         ::testing::Values("teapot-brass", "teapot-plastic", "teapot-matte",
                                           "red-light-red-ambient", "spotlight", "emissive",
                                           "object-light", "two-sided-flat", "phong-highlight"),
                         [](const ::testing::TestParamInfo<std::string>& i) {
                           std::string n = i.param;
                           for (char& c : n)
                             if (c == '-') c = '_';
                           return n;
                         });

// ---------------------------------------------------------------- translucency

TEST(Translucency, alphaBelowOneBlendsOverTheBackground) {
  // A plane of diffuse alpha 0.4 over a blue background: each pixel is 0.4 of the lit colour
  // plus 0.6 of the background (VTK's translucent pass), and an opaque plane is not blended.
  Scene s = with(R"("background": [0.2, 0.4, 0.9], "lights": [{"position": [0, 0, 1, 0]}],
      "material": {"diffuse": [1, 0.5, 0, 0.4]}, "global_ambient": [0, 0, 0, 1])");
  const Render r = render(plane(), s);
  const glm::ivec3 got = r.image.at(80, 60);
  const glm::dvec3 lit(1, 0.5, 0);  // n.l = 1 at the centre, no ambient, no specular
  for (int k = 0; k < 3; ++k)
    EXPECT_NEAR(got[k], 255 * (0.4 * lit[k] + 0.6 * s.background[k]), 2.0) << k;
  s.material.diffuse = Rgba(1, 0.5, 0, 1);
  const glm::ivec3 opaque = render(plane(), s).image.at(80, 60);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(opaque[k], 255 * lit[k], 1.0) << k;
}

// ---------------------------------------------------------------- lights that move

namespace {
double mean_difference(const Image& a, const Image& b) {
  double sum = 0;
  for (std::size_t i = 0; i < a.rgb.size(); ++i) sum += std::abs(int(a.rgb[i]) - int(b.rgb[i]));
  return sum / double(a.rgb.size());
}
}  // namespace

TEST(MovingLights, turntableTurnsObjectLightsNotWorldLights) {
  // A sphere turned about the view-up axis looks the same under a world light, and not under
  // a light in the object's frame, which turns with it.
  ExactSurface e = make_surface({Surface::sphere, 5, false, 1});
  const LoadedMesh sphere = as_loaded(std::move(e.mesh), "sphere");
  for (const char* frame : {"world", "object"}) {
    SCOPED_TRACE(frame);
    Scene s = with(std::string(R"("lights": [{"position": [1, 0.5, 1, 0], "frame": ")") + frame +
                   R"("}])");
    const Render a = render(sphere, s);
    s.transform = turned(s.transform, {0, 0, 0}, {0, 1, 0}, 90);
    const Render b = render(sphere, s);
    const double d = mean_difference(a.image, b.image);
    if (std::string(frame) == "world")
      EXPECT_LT(d, 0.5);
    else
      EXPECT_GT(d, 5.0);
  }
}

TEST(MovingLights, cameraLightsFollowTheEye) {
  // Moving the camera around a sphere: a camera-frame light follows (same image), a world one
  // stays (the lit side turns away).
  ExactSurface e = make_surface({Surface::sphere, 5, false, 1});
  const LoadedMesh sphere = as_loaded(std::move(e.mesh), "sphere");
  for (const char* frame : {"camera", "world"}) {
    SCOPED_TRACE(frame);
    Scene s = with(std::string(R"("lights": [{"position": [1, 0.5, 1, 0], "frame": ")") + frame +
                   R"("}])");
    const Render a = render(sphere, s);
    s.camera.position = glm::dvec3(5, 0, 0);
    const Render b = render(sphere, s);
    const double d = mean_difference(a.image, b.image);
    if (std::string(frame) == "camera")
      EXPECT_LT(d, 0.5);
    else
      EXPECT_GT(d, 5.0);
  }
}

// ---------------------------------------------------------------- a mesh out of view

// A valid scene renders even where nothing of the mesh is in view: the image is the
// background, and the program was built (VTK's frustum culler used to skip the actor, so no
// program was built and meshlit-shot took it for a failed build, exit 4). Background
// [0.2, 0.4, 0.6] -> 51, 102, 153 in every pixel.
TEST(OutOfView, cameraLookingAwayOrClippingTheMeshRendersTheBackground) {
  const char* cameras[] = {
      R"("camera": {"position": [0, 0, 5], "focal_point": [0, 0, 10], "view_up": [0, 1, 0]})",
      R"("camera": {"position": [0, 0, 5], "focal_point": [0, 0, 0], "view_up": [0, 1, 0],
          "clipping_range": [0.1, 0.2]})",
      R"("camera": {"position": [0, 0, 5], "focal_point": [0, 0, 0], "view_up": [0, 1, 0],
          "clipping_range": [10, 20]})"};
  for (const char* camera : cameras) {
    SCOPED_TRACE(camera);
    const Scene s = with(std::string(R"("background": [0.2, 0.4, 0.6], )") + camera);
    const Render r = render(plane(), s);
    EXPECT_GE(r.builds, 1) << "no shader program was built";
    int off = 0;
    for (int y = 0; y < r.image.h; ++y)
      for (int x = 0; x < r.image.w; ++x)
        if (r.image.at(x, y) != glm::ivec3(51, 102, 153)) ++off;
    EXPECT_EQ(off, 0) << "pixels other than the background";
  }
}

// ---------------------------------------------------------------- values beyond float

// The audit's case, predicted by hand at the centre pixel (the plane's point (0, 0, 0), normal
// +z, 5 from the eye). A light of diffuse 1e39 (beyond float) from (0.2, 0.1, 1), n.l =
// 1/sqrt(1.05) = 0.976, over material diffuse [0, 1, 0.5], ambient 0.2 under global ambient 0.2:
// red = 0.2 * 0.2 + 0.976 * 0 * 1e39 = 0.04 -> 10 (on the GPU it was 0: 0 * inf = NaN);
// green and blue saturate -> 255. And a global ambient of [1e39, 1e39, 0] over material
// ambient [0, 1e-39, 0.5] with no light: 0 * 1e39 = 0, 1e-39 * 1e39 = 1, 0.5 * 0 = 0 ->
// (0, 255, 0) (1e-39 is below float's normal range, so the product must be formed in double).
TEST(BeyondFloat, colourProductsAtTheCentreByHand) {
  const Render a = render(plane(), with(R"("lights": [{"position": [0.2, 0.1, 1, 0],
      "diffuse": [1e39, 1e39, 1e39, 1]}], "material": {"diffuse": [0, 1, 0.5, 1]})"));
  const glm::ivec3 got_a = a.image.at(80, 60);
  EXPECT_NEAR(got_a.r, 10, 1);
  EXPECT_EQ(got_a.g, 255);
  EXPECT_EQ(got_a.b, 255);
  const Render b = render(plane(), with(R"("lights": [], "global_ambient": [1e39, 1e39, 0, 1],
      "material": {"ambient": [0, 1e-39, 0.5, 1]})"));
  EXPECT_EQ(b.image.at(80, 60), glm::ivec3(0, 255, 0));
}

// ---------------------------------------------------------------- Phong's fold fallback

// Where the interpolated normal vanishes, Phong lights with the face normal, whose side follows
// the face's winding: a mirroring transform keeps the outside the front (docs/scene-format.md,
// two_sided). A quad in z = 0, counter-clockwise from +z, every file normal (0, 0, 0), a light
// from +z (world), no ambient. By hand at the centre: where the face normal is +z, n.l = 1 and
// the colour is d_m = 0.8 -> 204; where it is -z, 0; a back face of a two-sided scene is lit
// with the negated normal and back_material diffuse [0, 1, 0] -> (0, 255, 0).
TEST(PhongFold, faceNormalFollowsTheWindingThroughAMirror) {
  const std::string path = ::testing::TempDir() + "meshlit-fold-quad.obj";
  {
    std::FILE* f = std::fopen(path.c_str(), "w");
    ASSERT_NE(f, nullptr);
    std::fputs("v -1 -1 0\nv 1 -1 0\nv 1 1 0\nv -1 1 0\nvn 0 0 0\nf 1//1 2//1 3//1 4//1\n", f);
    std::fclose(f);
  }
  const LoadedMesh quad = read_mesh_file(path);
  struct Case {
    const char* fields;
    glm::ivec3 want;
  };
  const char* mirror = R"("transform": [{"scale": [-1, 1, 1]}])";
  const char* turn = R"("transform": [{"rotate": [180, 0, 1, 0]}])";
  const char* both = R"("transform": [{"scale": [-1, 1, 1]}, {"rotate": [180, 0, 1, 0]}])";
  const std::string two = R"("two_sided": true, "back_material": {"diffuse": [0, 1, 0, 1]}, )";
  const std::vector<std::pair<std::string, glm::ivec3>> cases = {
      {R"("transform": [])", {204, 204, 204}},
      {mirror, {204, 204, 204}},                // the mirrored outside is still +z
      {turn, {0, 0, 0}},                        // one-sided: the back face's own normal, -z
      {two + mirror, {204, 204, 204}},          // mirrored, seen from outside: front
      {two + turn, {0, 255, 0}},                // turned away: back
      {two + both, {0, 255, 0}},                // mirrored and turned away: back
  };
  for (const auto& [fields, want] : cases) {
    SCOPED_TRACE(fields);
    const Scene s = with(R"("normals": {"vertex": "file"}, "global_ambient": [0, 0, 0, 1],
        "lights": [{"position": [0, 0, 1, 0]}], )" + fields);
    const Render r = render(quad, s);
    const glm::ivec3 got = r.image.at(80, 60);
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(got[k], want[k], 1) << "channel " << k;
  }
}

// ---------------------------------------------------------------- every scale the format allows

// A plane at the ends of the scales the format allows, framed (the camera {} takes the framing
// camera) or seen from far, against the reference at every checked pixel. The GPU's lengths
// squared float vectors: 1e-20 squared underflowed (a normal or view vector of 0, ambient only),
// and eye coordinates past about 1.8e19 overflowed; and the camera itself was refused beyond
// 1e18, which framing a mesh within 1e18 exceeds (r / sin(15 degrees) = 5.5e18 here).
const PlaneCase kScaleCases[] = {
    {"framedAt1e18",
     R"("transform": [{"scale": [1e18, 1e18, 1e18]}], "camera": {}, "lights": [{"position": [0.3, 0.2, 1, 1], "frame": "object"}], "material": {"specular": [1, 1, 1, 1], "shininess": 20})"},
    // 4.3e20 away: the narrowest view of a portrait image, 1 degree high.
    {"framedAt1e18NarrowPortrait",
     R"("size": [60, 160], "transform": [{"scale": [1e18, 1e18, 1e18]}], "camera": {"view_angle": 1}, "lights": [{"position": [0.3, 0.2, 1, 1], "frame": "object"}], "material": {"specular": [1, 1, 1, 1], "shininess": 20})"},
    {"seenFrom3e20",
     R"("transform": [{"scale": [1e18, 1e18, 1e18]}], "camera": {"position": [0, 0, 3e20], "focal_point": [0, 0, 0], "view_angle": 1}, "lights": [{"position": [0.2, 0.3, 1, 0], "frame": "camera"}], "material": {"specular": [1, 1, 1, 1], "shininess": 20})"},
    {"scale1e15PointLight",
     R"("transform": [{"scale": [1e15, 1e15, 1e15]}], "camera": {}, "lights": [{"position": [0.3, 0.2, 1, 1], "frame": "object", "attenuation": [1, 0, 0]}], "material": {"specular": [1, 1, 1, 1], "shininess": 20})"},
    {"scale1e-20Headlight", R"("transform": [{"scale": [1e-20, 1e-20, 1e-20]}], "camera": {})"},
    {"scale1e-20PointLight",
     R"("transform": [{"scale": [1e-20, 1e-20, 1e-20]}], "camera": {}, "lights": [{"position": [0.3, 0.2, 1, 1], "frame": "object"}], "material": {"specular": [1, 1, 1, 1], "shininess": 20})"},
    // Lit from the camera frame at 1e-20: the view and light vectors of a point light.
    {"scale1e-20CameraPointLight",
     R"("transform": [{"scale": [1e-20, 1e-20, 1e-20]}], "camera": {}, "lights": [{"position": [1e-20, 0, 0, 1], "frame": "camera", "attenuation": [1, 0, 0]}], "material": {"specular": [1, 1, 1, 1], "shininess": 10})"},
};

class ScaleImage : public ::testing::TestWithParam<PlaneCase> {};

TEST_P(ScaleImage, matchesTheReferenceAtEveryPixel) {
  plane_error(GetParam().name, with(GetParam().json));
}

INSTANTIATE_TEST_SUITE_P(Cases, ScaleImage, ::testing::ValuesIn(kScaleCases),
                         [](const ::testing::TestParamInfo<PlaneCase>& i) {
                           std::string n = i.param.name;
                           for (char& c : n)
                             if (c == '-') c = '_';
                           return n;
                         });

// The interpolated normal itself at a scale of 1e-20, where the face normal would not do: a quad
// whose file normals all lean to (0.6, 0, 0.8), lit from +z (world). A uniform scale leaves the
// normal's direction, so by hand n.l = 0.8 and the colour is 0.2 * 0.2 + 0.8 * 0.8 = 0.68 ->
// 173 at the centre, at scale 1 and at 1e-20 (where the eye normal is 1e20 long and the
// interpolator's n/w, w about 5e-20, overflowed float); the face normal would give 214.
TEST(PhongScale, interpolatedNormalAtATinyScale) {
  const std::string path = ::testing::TempDir() + "meshlit-leaning-quad.obj";
  {
    std::FILE* f = std::fopen(path.c_str(), "w");
    ASSERT_NE(f, nullptr);
    std::fputs("v -1 -1 0\nv 1 -1 0\nv 1 1 0\nv -1 1 0\nvn 0.6 0 0.8\nf 1//1 2//1 3//1 4//1\n", f);
    std::fclose(f);
  }
  const LoadedMesh quad = read_mesh_file(path);
  for (const char* scale : {"1", "1e-20"}) {
    SCOPED_TRACE(scale);
    const std::string s = scale;
    const Render r = render(
        quad, with(R"("normals": {"vertex": "file"}, "camera": {}, "lights": [{"position": [0, 0, 1, 0]}],
            "transform": [{"scale": [)" + s + ", " + s + ", " + s + "]}]"));
    const glm::ivec3 got = r.image.at(80, 60);
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(got[k], 173, 1) << "channel " << k;
  }
}
