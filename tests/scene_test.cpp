// The scene format: defaults, every field read, every kind of error named by its JSON path.

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "lighting/model.hpp"
#include "lighting/mtl.hpp"
#include "lighting/scene_json.hpp"
#include "meshio/errors.hpp"

using namespace meshlit;

namespace {

Scene parse(const std::string& text) {
  return parse_scene(text, "scene.json");
}

}  // namespace

TEST(SceneDefaults, emptyObjectIsTheContractsDefaults) {
  const Scene s = parse("{}");
  EXPECT_EQ(s.width, 800);
  EXPECT_EQ(s.height, 600);
  EXPECT_EQ(s.background, Rgb(0));
  EXPECT_EQ(s.camera.view_angle_degrees, 30);
  EXPECT_FALSE(s.camera.position);
  EXPECT_EQ(s.shading, Shading::gouraud);
  EXPECT_EQ(s.specular, Highlight::blinn);
  EXPECT_EQ(s.normals.face, FaceNormalSource::newell);
  EXPECT_EQ(s.normals.vertex, VertexNormalSource::uniform);
  EXPECT_EQ(s.normals.crease_angle_degrees, 180);
  EXPECT_FALSE(s.two_sided);
  EXPECT_EQ(s.global_ambient, Rgba(0.2, 0.2, 0.2, 1));
  ASSERT_EQ(s.lights.size(), 1u);  // the headlight
  EXPECT_EQ(s.lights[0].frame, LightFrame::camera);
  EXPECT_EQ(s.lights[0].position, glm::dvec4(0, 0, 1, 0));
  const Material m = resolve(Material{}, s.material);
  EXPECT_EQ(m.diffuse, Rgba(0.8, 0.8, 0.8, 1));
  EXPECT_EQ(m.specular, Rgba(0, 0, 0, 1));
  EXPECT_EQ(m.shininess, 0);
}

TEST(SceneDefaults, aWrittenOutLightIsAWorldLightFromPlusZ) {
  const Scene s = parse(R"({"lights": [{}]})");
  ASSERT_EQ(s.lights.size(), 1u);
  EXPECT_EQ(s.lights[0].frame, LightFrame::world);
  EXPECT_EQ(s.lights[0].position, glm::dvec4(0, 0, 1, 0));
  EXPECT_EQ(s.lights[0].diffuse, Rgba(1, 1, 1, 1));
  EXPECT_EQ(s.lights[0].ambient, Rgba(0, 0, 0, 1));
  EXPECT_FALSE(s.lights[0].spot);
}

TEST(SceneDefaults, emptyLightListMeansNoLight) {
  EXPECT_TRUE(parse(R"({"lights": []})").lights.empty());
}

TEST(SceneDefaults, spotFieldsDefault) {
  const Scene s = parse(R"({"lights": [{"spot": {}}]})");
  ASSERT_TRUE(s.lights[0].spot);
  EXPECT_EQ(s.lights[0].spot->direction, glm::dvec3(0, 0, -1));
  EXPECT_EQ(s.lights[0].spot->cutoff_degrees, 90);
  EXPECT_EQ(s.lights[0].spot->exponent, 0);
}

TEST(SceneDefaults, backMaterialTakesTheFrontFieldByField) {
  const Scene s = parse(R"({"material": {"diffuse": [1, 0, 0, 1], "shininess": 7},
                             "back_material": {"diffuse": [0, 0, 1, 1]}})");
  const Material front = resolve(Material{}, s.material);
  const Material back = resolve(front, s.back_material);
  EXPECT_EQ(back.diffuse, Rgba(0, 0, 1, 1));
  EXPECT_EQ(back.shininess, 7);
  EXPECT_EQ(back.ambient, Rgba(0.2, 0.2, 0.2, 1));
}

TEST(SceneRead, theContractsExampleReadsAsWritten) {
  const Scene s = parse(R"({
  "mesh": "meshes/teapot.obj", "size": [640, 480], "background": [0.1, 0.1, 0.1],
  "camera": {"position": [0, 0, 5], "focal_point": [0, 0, 0], "view_up": [0, 1, 0],
             "view_angle": 30, "clipping_range": [0.1, 100]},
  "transform": [ {"rotate": [30, 1, 0, 0]}, {"translate": [4, 6, 8]}, {"scale": [1, 2, 1]} ],
  "shading": "phong", "specular": "phong",
  "normals": {"face": "cross", "vertex": "max", "crease_angle": 60},
  "two_sided": true, "global_ambient": [0.1, 0.2, 0.3, 1.0],
  "lights": [{"position": [1, 2, 3, 1], "frame": "object", "ambient": [0, 0, 0, 1],
              "diffuse": [2, 1, 1, 1], "specular": [1, 1, 1, 1], "attenuation": [1, 0.5, 0.25],
              "spot": {"direction": [-1, -2, -3], "cutoff": 30, "exponent": 10}}],
  "material": {"ambient": [0.2, 0.2, 0.2, 1.0], "diffuse": [1.0, 0.8, 0.0, 1.0],
               "specular": [1.0, 1.0, 1.0, 1.0], "emissive": [0.0, 0.0, 0.0, 1.0], "shininess": 100},
  "back_material": { "diffuse": [0.2, 0.2, 1.0, 1.0] }})");
  EXPECT_EQ(s.mesh, "meshes/teapot.obj");
  EXPECT_EQ(s.width, 640);
  EXPECT_EQ(*s.camera.clipping_range, (std::array<double, 2>{0.1, 100}));
  ASSERT_EQ(s.transform.size(), 3u);
  EXPECT_EQ(s.transform[0].kind, TransformStep::Kind::rotate);
  EXPECT_EQ(s.transform[0].value, glm::dvec4(30, 1, 0, 0));
  EXPECT_EQ(s.transform[2].kind, TransformStep::Kind::scale);
  EXPECT_EQ(s.shading, Shading::phong);
  EXPECT_EQ(s.specular, Highlight::phong);
  EXPECT_EQ(s.normals.face, FaceNormalSource::cross);
  EXPECT_EQ(s.normals.vertex, VertexNormalSource::max);
  EXPECT_EQ(s.normals.crease_angle_degrees, 60);
  EXPECT_TRUE(s.two_sided);
  EXPECT_EQ(s.lights[0].frame, LightFrame::object);
  EXPECT_EQ(s.lights[0].diffuse, Rgba(2, 1, 1, 1));  // lights may be brighter than 1
  EXPECT_EQ(s.lights[0].attenuation, glm::dvec3(1, 0.5, 0.25));
  EXPECT_EQ(s.lights[0].spot->cutoff_degrees, 30);
  EXPECT_EQ(*s.material.shininess, 100);
  EXPECT_EQ(*s.back_material.diffuse, Rgba(0.2, 0.2, 1, 1));
  EXPECT_FALSE(s.back_material.ambient);
}

TEST(SceneRead, savedSceneReadsBackIdentically) {
  const std::string text = R"({"mesh": "m.obj", "size": [3, 5], "background": [0.1, 0.25, 1],
    "camera": {"position": [0.1, 0.2, 5.000000000000001], "view_angle": 12.5, "view": "iso",
               "azimuth": -33.25, "elevation": 1e-3, "zoom": 1.75},
    "transform": [{"rotate": [33.3, 0, 1, 1]}, {"scale": [1, -2, 3]}], "shading": "flat",
    "lights": [{"position": [1e-7, 2, 3, 0.5], "spot": {"cutoff": 89.9999}}, {}],
    "material": {"emissive": [0.1, 0.2, 0.3, 0.4]}, "back_material": {"shininess": 3}})";
  const Scene a = parse(text);
  const Scene b = parse(scene_to_json(a));
  EXPECT_EQ(scene_to_json(a), scene_to_json(b));
  EXPECT_EQ(b.camera.position->z, 5.000000000000001);
  EXPECT_EQ(b.lights[0].position.x, 1e-7);
  EXPECT_EQ(b.lights[0].spot->cutoff_degrees, 89.9999);
  EXPECT_EQ(*b.material.emissive, Rgba(0.1, 0.2, 0.3, 0.4));
  EXPECT_FALSE(b.material.diffuse);
  EXPECT_FALSE(b.camera.focal_point);
  EXPECT_EQ(b.camera.view, Camera::View::iso);
  EXPECT_EQ(b.camera.azimuth_degrees, -33.25);
  EXPECT_EQ(b.camera.elevation_degrees, 1e-3);
  EXPECT_EQ(b.camera.zoom, 1.75);
}

struct BadScene {
  const char* name;
  const char* json;
  const char* place;  // the JSON path (or "line L, column C" for syntax)
  const char* cause;  // a piece of the cause
};

const BadScene kBadScenes[] = {
    {"notJson", "{\"size\": [1, 2]", "line 1, column 16", "not valid JSON"},
    {"syntaxOnLineThree", "{\n\"shading\": \"flat\",\n  oops}", "line 3, column 3",
     "not valid JSON"},
    {"topLevelArray", "[1, 2]", "(top level)", "an object"},
    {"unknownTopKey", R"({"lite": []})", "lite", "unknown key"},
    // A long key is cut in the path: a hostile 10 MB key made a 10 MB error line.
    {"unknownLongKey", R"({"light_colour_of_the_first_light_in_the_scene_x": 1})",
     "light_colour_of_the_first_light_in_the_s... (46 bytes)", "unknown key"},
    {"unknownLightKey", R"({"lights": [{}, {"colour": [1, 1, 1, 1]}]})", "lights[1].colour",
     "unknown key"},
    {"sizeWrongLength", R"({"size": [800]})", "size", "[width, height]"},
    {"sizeNotWhole", R"({"size": [800.5, 600]})", "size[0]", "whole number"},
    {"sizeTooBig", R"({"size": [800, 20000]})", "size[1]", "from 1 to 16384"},
    {"sizeZero", R"({"size": [0, 600]})", "size[0]", "from 1 to 16384"},
    {"backgroundOutOfRange", R"({"background": [0, 0, 1.5]})", "background[2]", "in [0, 1]"},
    {"backgroundString", R"({"background": "black"})", "background", "an array of 3 numbers"},
    {"meshNotString", R"({"mesh": 3})", "mesh", "a string"},
    {"meshWithANul", R"({"mesh": "evil\u0000.obj"})", "mesh", "without a NUL"},
    {"viewAngleTooWide", R"({"camera": {"view_angle": 180}})", "camera.view_angle", "[1, 179]"},
    {"clippingReversed", R"({"camera": {"clipping_range": [10, 1]}})", "camera.clipping_range",
     "0 < near < far"},
    {"clippingNearZero", R"({"camera": {"clipping_range": [0, 1]}})", "camera.clipping_range",
     "0 < near < far"},
    {"viewUpAlongView",
     R"({"camera": {"position": [0, 0, 5], "focal_point": [0, 0, 0], "view_up": [0, 0, 2]}})",
     "camera.view_up", "not parallel"},
    {"viewUpZero", R"({"camera": {"view_up": [0, 0, 0]}})", "camera.view_up", "non-zero"},
    {"keyTwiceAtTopLevel", R"({"size": [64, 48], "shading": "flat", "size": [32, 24]})", "size",
     "given twice"},
    {"keyTwiceInALight", R"({"lights": [{}, {"frame": "camera", "frame": "world"}]})",
     "lights[1].frame", "given twice"},
    {"keyTwiceInASpot", R"({"lights": [{"spot": {"cutoff": 10, "exponent": 1, "cutoff": 20}}]})",
     "lights[0].spot.cutoff", "given twice"},
    {"keyTwiceInATransformStep", R"({"transform": [{"scale": [1, 1, 1]}, {"rotate": [1, 0, 0, 1], "rotate": [2, 0, 0, 1]}]})",
     "transform[1].rotate", "given twice"},
    {"transformOverflows", R"({"transform": [{"scale": [1e300, 1, 1]}, {"scale": [1e300, 1, 1]}]})",
     "transform", "invertible matrix in double precision"},
    {"transformCollapses", R"({"transform": [{"scale": [1e-300, 1, 1]}, {"scale": [1e-300, 1, 1]}]})",
     "transform", "invertible matrix in double precision"},
    {"cameraBeyondSinglePrecision", R"({"camera": {"position": [1e300, 0, 0]}})", "camera.position",
     "within 1e30"},
    {"focalPointBeyondSinglePrecision", R"({"camera": {"focal_point": [0, -2e30, 0]}})",
     "camera.focal_point", "within 1e30"},
    {"viewUnknown", R"({"camera": {"view": "side"}})", "camera.view", "\"front\" or \"back\""},
    {"zoomZero", R"({"camera": {"zoom": 0}})", "camera.zoom", "> 0"},
    {"zoomNegative", R"({"camera": {"zoom": -2}})", "camera.zoom", "> 0"},
    {"azimuthString", R"({"camera": {"azimuth": "left"}})", "camera.azimuth", "a number"},
    {"elevationNull", R"({"camera": {"elevation": null}})", "camera.elevation", "a number"},
    {"cameraAtFocalPoint", R"({"camera": {"position": [1, 1, 1], "focal_point": [1, 1, 1]}})",
     "camera.focal_point", "away from"},
    // VTK moves a focal point nearer than 1e-20 and the image was the background alone (a hunt);
    // 1e-20 itself renders (ScaleImage's cameras are farther; this one is the edge).
    {"cameraNearerThan1e20thOfItsFocalPoint",
     R"({"camera": {"position": [0.3, 0.2, 1e-21], "focal_point": [0.3, 0.2, 0]}})",
     "camera.focal_point", "at least 1e-20 from the camera position"},
    {"transformTwoKeys", R"({"transform": [{"rotate": [1, 0, 0, 1], "scale": [1, 1, 1]}]})",
     "transform[0]", "exactly one"},
    {"transformEmptyStep", R"({"transform": [{}]})", "transform[0]", "exactly one"},
    {"scaleZero", R"({"transform": [{"translate": [1, 2, 3]}, {"scale": [1, 0, 1]}]})",
     "transform[1].scale", "non-zero"},
    {"rotateZeroAxis", R"({"transform": [{"rotate": [30, 0, 0, 0]}]})", "transform[0].rotate",
     "non-zero rotation axis"},
    {"rotateThreeNumbers", R"({"transform": [{"rotate": [30, 1, 0]}]})", "transform[0].rotate",
     "4 numbers"},
    {"shadingUnknown", R"({"shading": "smooth"})", "shading",
     "\"flat\" or \"gouraud\" or \"phong\""},
    {"specularUnknown", R"({"specular": "cook-torrance"})", "specular", "\"blinn\" or \"phong\""},
    {"faceNormalsUnknown", R"({"normals": {"face": "best"}})", "normals.face",
     "\"newell\" or \"cross\""},
    {"creaseTooBig", R"({"normals": {"crease_angle": 181}})", "normals.crease_angle", "[0, 180]"},
    {"twoSidedNumber", R"({"two_sided": 1})", "two_sided", "true or false"},
    {"globalAmbientNegative", R"({"global_ambient": [0.2, -0.1, 0.2, 1]})", "global_ambient[1]",
     ">= 0"},
    {"nineLights", R"({"lights": [{}, {}, {}, {}, {}, {}, {}, {}, {}]})", "lights", "at most 8"},
    {"lightPositionThree", R"({"lights": [{"position": [1, 2, 3]}]})", "lights[0].position",
     "4 numbers"},
    {"lightAtInfinityNowhere", R"({"lights": [{"position": [0, 0, 0, 0]}]})", "lights[0].position",
     "non-zero direction"},
    {"frameUnknown", R"({"lights": [{"frame": "eye"}]})", "lights[0].frame", "\"camera\""},
    {"lightColourNegative", R"({"lights": [{"diffuse": [1, 1, -1, 1]}]})", "lights[0].diffuse[2]",
     ">= 0"},
    {"attenuationAllZero", R"({"lights": [{"attenuation": [0, 0, 0]}]})", "lights[0].attenuation",
     "not all 0"},
    {"attenuationNegative", R"({"lights": [{"attenuation": [1, -1, 0]}]})",
     "lights[0].attenuation[1]", ">= 0"},
    {"spotCutoffOver90", R"({"lights": [{}, {"spot": {"cutoff": 120}}]})", "lights[1].spot.cutoff",
     "[0, 90]"},
    {"spotExponentNegative", R"({"lights": [{"spot": {"exponent": -1}}]})",
     "lights[0].spot.exponent", ">= 0"},
    {"spotDirectionZero", R"({"lights": [{"spot": {"direction": [0, 0, 0]}}]})",
     "lights[0].spot.direction", "non-zero"},
    {"spotUnknownKey", R"({"lights": [{"spot": {"angle": 3}}]})", "lights[0].spot.angle",
     "unknown key"},
    {"materialColourOverOne", R"({"material": {"diffuse": [1, 0.8, 1.2, 1]}})",
     "material.diffuse[2]", "in [0, 1]"},
    {"materialAlphaMissing", R"({"material": {"diffuse": [1, 0.8, 0]}})", "material.diffuse",
     "4 numbers"},
    {"shininessNegative", R"({"material": {"shininess": -2}})", "material.shininess", ">= 0"},
    {"shininessString", R"({"material": {"shininess": "high"}})", "material.shininess", "a number"},
    {"backMaterialUnknownKey", R"({"back_material": {"colour": [1, 1, 1, 1]}})",
     "back_material.colour", "unknown key"},
    // A number beyond a double is named by the path of the value the parser stopped in.
    {"numberTooBigIsNotFinite", R"({"material": {"shininess": 1e999}})", "material.shininess",
     "out of the range"},
    {"numberTooBigInASpot", R"({"lights": [{"spot": {"cutoff": 1e999}}]})",
     "lights[0].spot.cutoff", "out of the range"},
    {"numberTooBigInAnArray", R"({"background": [0, -1e999, 0]})", "background[1]",
     "out of the range"},
    {"numberTooBigFirstInAnArray", R"({"background": [1e999, 0, 0]})", "background[0]",
     "out of the range"},
    {"numberTooBigAfterObjects",
     R"({"lights": [{}, {"frame": "world", "position": [0, 0, 1e400, 1]}]})",
     "lights[1].position[2]", "out of the range"},
    {"numberTooBigAfterAStep",
     R"({"transform": [{"scale": [1, 1, 1]}, {"translate": [1e999, 0, 0]}]})",
     "transform[1].translate[0]", "out of the range"},
    {"numberTooBigAfterANestedArray", R"({"size": [[1, 2], 1e999]})", "size[1]",
     "out of the range"},
    {"numberTooBigAtTheTop", "1e999", "(top level)", "out of the range"},
    {"nullValue", R"({"two_sided": null})", "two_sided", "true or false"},
    {"lightBeyondDoubleOnceDividedByW", R"({"lights": [{"position": [1, 0, 0, 1e-320]}]})",
     "lights[0].position", "within double's range"},
    {"nestedTooDeep",
     "{\"mesh\": [[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]}", "line 1",
     "nested deeper"},
};

class BadSceneTest : public ::testing::TestWithParam<BadScene> {};

TEST_P(BadSceneTest, isAnInputErrorNamingThePath) {
  const BadScene& c = GetParam();
  try {
    parse(c.json);
    FAIL() << "accepted: " << c.json;
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "scene.json");
    if (std::string(c.place).size()) {
      EXPECT_EQ(e.place(), c.place) << e.what();
    }
    EXPECT_NE(e.cause().find(c.cause), std::string::npos) << e.what();
    EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << "one line: " << e.what();
  }
}

INSTANTIATE_TEST_SUITE_P(Cases, BadSceneTest, ::testing::ValuesIn(kBadScenes),
                         [](const ::testing::TestParamInfo<BadScene>& i) {
                           return std::string(i.param.name);
                         });

TEST(SceneRead, anIntegerOfFourHundredDigitsIsNamedByItsPath) {
  try {
    parse(R"({"camera": {"zoom": 1)" + std::string(400, '0') + "}}");
    FAIL() << "accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.place(), "camera.zoom") << e.what();
    EXPECT_NE(e.cause().find("out of the range"), std::string::npos) << e.what();
  }
}

TEST(SceneRead, bytesAfterANulAreAnError) {
  // nlohmann would stop at the NUL and read {"size": [64, 48]} alone.
  const std::string text("{\"size\": [64, 48]}\0{\"size\": [1, 1]}", 35);
  try {
    parse(text);
    FAIL() << "accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.place(), "line 1, column 19");
    EXPECT_NE(e.cause().find("NUL byte"), std::string::npos) << e.what();
  }
}

TEST(SceneRead, aPngGivenAsASceneSaysSo) {
  static const char kPng[] = "\x89PNG\r\n\x1a\n\0\0\0\rIHDR\0\0\0\x40[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[";
  const std::string png(kPng, sizeof kPng - 1);  // the NULs inside are part of it
  try {
    parse(png);
    FAIL() << "accepted";
  } catch (const InputError& e) {
    EXPECT_NE(e.cause().find("not a JSON text"), std::string::npos) << e.what();
  }
}

TEST(SceneRead, aTinyRotationAxisIsADirection) {
  // 1e-320 is a denormal: normalizing it the plain way underflows to NaN.
  const Scene s = parse(R"({"transform": [{"rotate": [90, 1e-320, 0, 0]}]})");
  const glm::dmat4 m = model_matrix(s.transform);
  const glm::dvec4 y = m * glm::dvec4(0, 1, 0, 0);  // about +x, y turns to +z
  EXPECT_NEAR(y.x, 0, 1e-15);
  EXPECT_NEAR(y.y, 0, 1e-15);
  EXPECT_NEAR(y.z, 1, 1e-15);
}

TEST(Messages, controlBytesFromAFileAreEscaped) {
  const InputError e("evil\x1b[2J.obj", "line 3", "unknown keyword '\x1b]0;pwned\x07'");
  const std::string w = e.what();
  for (const char c : w) EXPECT_FALSE(static_cast<unsigned char>(c) < 0x20 || c == 0x7f) << w;
  EXPECT_EQ(w, "evil\\x1b[2J.obj:line 3: unknown keyword '\\x1b]0;pwned\\x07'");
  EXPECT_EQ(e.file(), "evil\x1b[2J.obj") << "the raw name stays available to code";
}

TEST(SceneRead, theSameKeyInTwoObjectsIsFine) {
  const Scene s = parse(R"({"lights": [{"frame": "camera"}, {"frame": "object", "spot": {"cutoff": 5}}],
      "material": {"shininess": 3}, "back_material": {"shininess": 4}})");
  EXPECT_EQ(s.lights[1].frame, LightFrame::object);
  EXPECT_EQ(*s.back_material.shininess, 4);
}

// A hostile object of 300k keys (3.6 MB, under the 16 MiB limit) with one repeated at the end:
// the repeat is found in a hash set, not by searching the keys before it (100k keys took 21 s
// that way; the ctest TIMEOUT is the guard here).
TEST(SceneRead, aRepeatAmongThreeHundredThousandKeysIsFoundInLinearTime) {
  std::string text = "{";
  for (int i = 0; i < 300000; ++i) text += "\"k" + std::to_string(i) + "\": 0, ";
  text += "\"k0\": 1}";
  try {
    parse(text);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.place(), "k0");
    EXPECT_NE(e.cause().find("given twice"), std::string::npos) << e.what();
  }
}

// The contract bounds the mesh's coordinates, not the lights': a point light at 1e19 or at
// 1e300 (divided through) is a valid scene.
TEST(SceneRead, aPointLightFarBeyondTheMeshLimitIsRead) {
  const Scene s = parse(R"({"lights": [{"position": [1e19, 0, 0, 1]}, {"position": [0, 1, 0, 1e-300]}]})");
  EXPECT_EQ(s.lights[0].position.x, 1e19);
  EXPECT_EQ(s.lights[1].position.w, 1e-300);
}

// The format sets no limit on the transform's steps: 5000 turns of 0.072 degrees about z are
// one full turn. (meshlit's own limit is 10000 objects in an array, below.)
TEST(SceneRead, fiveThousandTransformStepsAreRead) {
  std::string text = "{\"transform\": [";
  for (int i = 0; i < 5000; ++i) text += std::string(i ? ", " : "") + "{\"rotate\": [0.072, 0, 0, 1]}";
  const Scene s = parse(text + "]}");
  ASSERT_EQ(s.transform.size(), 5000u);
  const glm::dmat4 m = model_matrix(s.transform);
  EXPECT_NEAR(m[0][0], 1, 1e-9);
  EXPECT_NEAR(m[0][1], 0, 1e-9);
}

// An array of objects costs the JSON parser n^2 (a 16 MiB transform took 4 minutes): past
// 10000 objects it is refused while parsing, at the element, in well under ctest's TIMEOUT.
TEST(SceneRead, anArrayOfMoreThanTenThousandObjectsIsRefusedWhileParsing) {
  for (const char* key : {"transform", "lights", "unknown"}) {
    std::string text = std::string("{\"") + key + "\": [";
    for (int i = 0; i < 20000; ++i) text += std::string(i ? ", " : "") + "{\"rotate\": [1, 1, 0, 0]}";
    try {
      parse(text + "]}");
      FAIL() << key;
    } catch (const InputError& e) {
      EXPECT_EQ(e.place(), std::string(key) + "[10000]");
      EXPECT_NE(e.cause().find("more than 10000 elements"), std::string::npos) << e.what();
    }
  }
}

TEST(SceneRead, aSceneLargerThan16MiBIsRefused) {
  const std::string big = "{\"mesh\": \"" + std::string(std::size_t(17) << 20, 'x') + "\"}";
  try {
    parse(big);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(e.cause().find("16 MiB"), std::string::npos) << e.what();
  }
}

TEST(SceneRead, missingFileIsAnInputError) {
  EXPECT_THROW(read_scene_file("/nonexistent/scene.json"), InputError);
}

TEST(Mtl, firstMaterialFillsTheFields) {
  const MaterialOverrides m = parse_mtl(
      "# two materials\nnewmtl brass\nKa 0.3 0.2 0.05\nKd 0.8 0.6 0.1\nKs 1 0.9 0.8\nKe 0 0 "
      "0.1\nNs 27.9\nd 0.5\n"
      "illum 2\nmap_Kd brass.png\nnewmtl other\nKd 0 0 1\n",
      "m.mtl");
  EXPECT_EQ(*m.ambient, Rgba(0.3, 0.2, 0.05, 1));
  EXPECT_EQ(*m.diffuse, Rgba(0.8, 0.6, 0.1, 0.5));  // d is the diffuse alpha
  EXPECT_EQ(*m.specular, Rgba(1, 0.9, 0.8, 1));
  EXPECT_EQ(*m.emissive, Rgba(0, 0, 0.1, 1));
  EXPECT_EQ(*m.shininess, 27.9);  // Ns is the exponent itself
  // The scene's material overrides it field by field.
  const MaterialOverrides scene_material =
      parse_scene(R"({"material": {"shininess": 5}})", "s").material;
  const Material r = resolve(Material{}, layered(m, scene_material));
  EXPECT_EQ(r.shininess, 5);
  EXPECT_EQ(r.diffuse, Rgba(0.8, 0.6, 0.1, 0.5));
}

TEST(Mtl, badValuesNameTheLine) {
  try {
    parse_mtl("newmtl a\nKd 0.5 0.5\n", "m.mtl");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.place(), "line 2");
    EXPECT_NE(e.cause().find("3 numbers"), std::string::npos);
  }
  EXPECT_THROW(parse_mtl("newmtl a\nKs 1.5 0 0\n", "m.mtl"), InputError);
  EXPECT_THROW(parse_mtl("newmtl a\nNs high\n", "m.mtl"), InputError);
}

// The MTL format's other colour forms: one number is grey (g = b = r); `xyz` is CIE XYZ, D65
// white (0.9505, 1, 1.089) being sRGB white and Y alone grey; a spectral curve is not read and
// leaves the field unset. (A hunt: each was refused.)
TEST(Mtl, greyXyzAndSpectralColours) {
  const MaterialOverrides m = parse_mtl(
      "newmtl a\nKd 0.5\nKs xyz 0.9505 1 1.089\nKa spectral x.rfl 1.0\nKe xyz 0.25\n", "m.mtl");
  EXPECT_EQ(*m.diffuse, Rgba(0.5, 0.5, 0.5, 1));
  for (int k = 0; k < 3; ++k) EXPECT_NEAR((*m.specular)[k], 1.0, 2e-3) << k;
  EXPECT_FALSE(m.ambient.has_value());
  // X = Y = Z = 0.25: the matrix's rows sum to 1.2059, 0.9550 and 0.9088 (then clamped to 1).
  EXPECT_NEAR(m.emissive->r, 0.25 * (3.2404542 - 1.5371385 - 0.4985314), 1e-12);
  EXPECT_NEAR(m.emissive->g, 0.25 * (-0.9692660 + 1.8760108 + 0.0415560), 1e-12);
}

// XYZ past 1e300: the products overflowed and inf - inf made the red NaN, drawn as 0 (a hunt:
// Kd xyz 1.2e308 x3 rendered cyan). Scaled, X = Y = Z = 1.2e308 is white, as 1e300 is; and
// a large X alone is red and magenta's clamp: (1, 0, 1).
TEST(Mtl, xyzPastDoublesProductsIsClampedNotNaN) {
  const struct {
    const char* xyz;
    Rgba want;
  } cases[] = {{"1.2e308 1.2e308 1.2e308", Rgba(1, 1, 1, 1)},
               {"1e300 1e300 1e300", Rgba(1, 1, 1, 1)},
               {"1.7e308 0 0", Rgba(1, 0, 1, 1)}};
  for (const auto& c : cases) {
    SCOPED_TRACE(c.xyz);
    const MaterialOverrides m = parse_mtl(std::string("newmtl a\nKd xyz ") + c.xyz + "\n", "m.mtl");
    EXPECT_EQ(*m.diffuse, c.want);
  }
}

// Lines end in LF, CRLF or a lone CR, as in the mesh formats (a hunt: a CR-only file was one
// line, its Kd silently ignored).
TEST(Mtl, everyLineEndingIsALineEnd) {
  for (const char* text : {"newmtl a\nKd 1 0 0\nNs 5\n", "newmtl a\r\nKd 1 0 0\r\nNs 5\r\n",
                           "newmtl a\rKd 1 0 0\rNs 5\r", "newmtl a\rKd 1 0 0\rNs 5"}) {
    const MaterialOverrides m = parse_mtl(text, "m.mtl");
    ASSERT_TRUE(m.diffuse.has_value());
    EXPECT_EQ(*m.diffuse, Rgba(1, 0, 0, 1));
    EXPECT_EQ(*m.shininess, 5);
  }
  try {
    parse_mtl("newmtl a\rKd 1 0 0\rNs x\r", "m.mtl");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.place(), "line 3");
  }
}

// `mtllib` may name several files; the first that is there beside the OBJ is the library.
// (A hunt: "a.mtl b.mtl" was taken as one name.)
TEST(Mtl, libraryIsTheFirstNamedFileThatExists) {
  const std::string dir = ::testing::TempDir() + "mtllib";
  std::filesystem::create_directories(dir);
  { std::ofstream(dir + "/b.mtl") << "newmtl x\nKd 1 0 0\n"; }
  { std::ofstream(dir + "/with space.mtl") << "newmtl y\n"; }
  const std::string obj = dir + "/m.obj";
  EXPECT_EQ(material_library_path(obj, "a.mtl b.mtl"), dir + "/b.mtl");
  EXPECT_EQ(material_library_path(obj, "with space.mtl"), dir + "/with space.mtl");
  EXPECT_EQ(material_library_path(obj, "a.mtl"), "");
  EXPECT_EQ(material_library_path(obj, "a.mtl c.mtl"), "");
}

// The contract's defaults for the fields the render checks never vary: they predict from the
// parsed Scene, so a wrong default would pass them all.
TEST(SceneDefaults, everyWrittenOutLightAndMaterialFieldIsTheContracts) {
  const Scene s = parse(R"({"lights": [{"spot": {}}]})");
  ASSERT_EQ(s.lights.size(), 1u);
  const Light& l = s.lights[0];
  EXPECT_EQ(l.specular, Rgba(1, 1, 1, 1));
  EXPECT_EQ(l.attenuation, glm::dvec3(1, 0, 0));
  ASSERT_TRUE(l.spot);
  EXPECT_EQ(l.spot->direction, glm::dvec3(0, 0, -1));
  EXPECT_EQ(l.spot->cutoff_degrees, 90);
  EXPECT_EQ(l.spot->exponent, 0);
  const Material m = resolve(Material{}, s.material);
  EXPECT_EQ(m.ambient, Rgba(0.2, 0.2, 0.2, 1));
  EXPECT_EQ(m.emissive, Rgba(0, 0, 0, 1));
  const Material back = resolve(m, s.back_material);
  EXPECT_EQ(back.diffuse, m.diffuse);
}

// Each range's ends: the last value in is accepted, the first one out refused.
TEST(SceneLimits, theEndsOfEachRange) {
  for (const char* ok :
       {R"({"size": [16384, 1]})", R"({"size": [1, 16384]})",
        R"({"lights": [{}, {}, {}, {}, {}, {}, {}, {}]})", R"({"camera": {"view_angle": 1}})",
        R"({"camera": {"view_angle": 179}})", R"({"normals": {"crease_angle": 0}})",
        R"({"normals": {"crease_angle": 180}})", R"({"lights": [{"spot": {"cutoff": 0}}]})",
        R"({"lights": [{"spot": {"cutoff": 90}}]})", R"({"material": {"shininess": 0}})",
        R"({"lights": [{"diffuse": [5, 0, 0, 1]}]})", "{}  \n\t\r\n "}) {
    SCOPED_TRACE(ok);
    EXPECT_NO_THROW(parse(ok));
  }
  for (const char* bad :
       {R"({"size": [16385, 1]})", R"({"size": [1, 16385]})",
        R"({"camera": {"view_angle": 0.999}})", R"({"camera": {"view_angle": 179.001}})",
        R"({"normals": {"crease_angle": 180.001}})", R"({"normals": {"crease_angle": -0.001}})",
        R"({"lights": [{"spot": {"cutoff": 90.001}}]})", R"({"lights": [{"spot": {"cutoff": -1}}]})",
        R"({"lights": [{"diffuse": [-0.001, 0, 0, 1]}]})", R"({"material": {"diffuse": [1.001, 0, 0, 1]}})"}) {
    SCOPED_TRACE(bad);
    EXPECT_THROW(parse(bad), InputError);
  }
}

// Anything but white space after the object is an error.
TEST(SceneRead, anythingAfterTheObjectIsAnError) {
  for (const char* bad : {"{} x", "{}{}", "{} []", "{} 0", "{} //", "{}\n}", "{} \"\""}) {
    SCOPED_TRACE(bad);
    EXPECT_THROW(parse(bad), InputError);
  }
}
// The view-up against the view direction, at every scale a double holds: parallel is a sine of
// the angle between them of at most 1e-9 (docs/scene-format.md), whatever their lengths. Each
// case's sine is worked out by hand in its comment; the camera looks down -z from (0, 0, 5)
// unless it says otherwise.
struct ViewUpCase {
  const char* name;
  const char* camera;  // the camera object
  bool parallel;
};

const ViewUpCase kViewUpCases[] = {
    // (1, 1, 0)/sqrt(2) against (0, 0, -1): sine 1. The raw cross product of 1e300s overflowed.
    {"hugeUp", R"("position": [0, 0, 5], "focal_point": [0, 0, 0], "view_up": [1e300, 1e300, 0])",
     false},
    // The same direction at 1e-300: the raw products underflowed to 0.
    {"tinyUp", R"("position": [0, 0, 5], "focal_point": [0, 0, 0], "view_up": [1e-300, 1e-300, 0])",
     false},
    // The smallest subnormal along x: sine 1.
    {"subnormalUp", R"("position": [0, 0, 5], "focal_point": [0, 0, 0], "view_up": [5e-324, 0, 0])",
     false},
    // Near double's largest in every component: (1, 1, 1)/sqrt(3), sine sqrt(2/3).
    {"maximalUp",
     R"("position": [0, 0, 5], "focal_point": [0, 0, 0], "view_up": [1.7e308, 1.7e308, 1.7e308])",
     false},
    // (1e-8, 0, 1): sine 1e-8 / sqrt(1 + 1e-16) = 1e-8, above 1e-9.
    {"offBy1e-8", R"("position": [0, 0, 5], "focal_point": [0, 0, 0], "view_up": [1e-8, 0, 1])",
     false},
    // (1e-10, 0, 1): sine 1e-10, below 1e-9: parallel.
    {"offBy1e-10", R"("position": [0, 0, 5], "focal_point": [0, 0, 0], "view_up": [1e-10, 0, 1])",
     true},
    // (1e-13, 0, 1), the audit's case: sine 1e-13, parallel.
    {"offBy1e-13", R"("position": [0, 0, 5], "focal_point": [0, 0, 0], "view_up": [1e-13, 0, 1])",
     true},
    // Exactly along the view, at three scales.
    {"alongAtTwo", R"("position": [0, 0, 5], "focal_point": [0, 0, 0], "view_up": [0, 0, 2])", true},
    {"alongAt1e300", R"("position": [0, 0, 5], "focal_point": [0, 0, 0], "view_up": [0, 0, -1e300])",
     true},
    {"alongAt1e-300", R"("position": [0, 0, 5], "focal_point": [0, 0, 0], "view_up": [0, 0, 1e-300])",
     true},
    // (1e300, 0, 1e308): sine 1e-8 at the top of the range, not parallel; (1e-310, 0, 1e-300):
    // sine 1e-10 among subnormals, parallel.
    {"offBy1e-8Huge",
     R"("position": [0, 0, 5], "focal_point": [0, 0, 0], "view_up": [1e300, 0, 1e308])", false},
    {"offBy1e-10Tiny",
     R"("position": [0, 0, 5], "focal_point": [0, 0, 0], "view_up": [1e-310, 0, 1e-300])", true},
    // A view 2e18 long along x, up y: sine 1.
    {"longView",
     R"("position": [1e18, 0, 0], "focal_point": [-1e18, 0, 0], "view_up": [0, 1, 0])", false},
    // A view 1.4e-20 long, the shortest VTK's camera keeps (a nearer focal point is refused
    // now: BadScene cameraNearerThan1e20thOfItsFocalPoint; this case had been 1e-300 long),
    // (1, 1, 0) direction, up (1, 1, 1e-12): sine about 1e-12/sqrt(2).
    {"tinyViewNearlyAlong",
     R"("position": [0, 0, 0], "focal_point": [1e-20, 1e-20, 0], "view_up": [1, 1, 1e-12])",
     true},
};

class ViewUpTest : public ::testing::TestWithParam<ViewUpCase> {};

TEST_P(ViewUpTest, isParallelOnlyWithinTheTolerance) {
  const std::string text = std::string(R"({"camera": {)") + GetParam().camera + "}}";
  if (!GetParam().parallel) {
    EXPECT_NO_THROW(parse(text));
    return;
  }
  try {
    parse(text);
    FAIL() << "accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.place(), "camera.view_up");
    EXPECT_NE(std::string(e.what()).find("not parallel"), std::string::npos) << e.what();
  }
}

INSTANTIATE_TEST_SUITE_P(Cases, ViewUpTest, ::testing::ValuesIn(kViewUpCases),
                         [](const ::testing::TestParamInfo<ViewUpCase>& i) {
                           std::string n = i.param.name;
                           for (char& c : n)
                             if (c == '-') c = '_';
                           return n;
                         });
