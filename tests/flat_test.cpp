// Flat shading against the contract, in images: "lighting is evaluated once per face, with the
// face normal, at the face's centroid (the mean of its vertices), and the whole face gets that
// colour"; a polygon of more than three vertices is drawn as a fan from its first vertex and
// every triangle of the fan gets the whole polygon's values. The polygon here is a hexagon
// whose corners alternate in depth, so its fan triangles' own normals and centroids are far
// from the polygon's: a renderer that lit a triangle's values would show 4 colours, or one
// wrong colour. Newell's normal and the centroid are worked out below with this file's own
// arithmetic; the camera, model and lights come from tests/contract.hpp; the CPU reference
// (lighting/model.hpp) is only asked for the equation at that one point.
// Metric: every pixel the polygon covers must be one colour (exact), within 2/255 per channel
// of the prediction.

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <glm/geometric.hpp>
#include <glm/matrix.hpp>

#include <vtkActor.h>
#include <vtkCellArray.h>
#include <vtkPoints.h>
#include <vtkProperty.h>
#include <vtkRenderer.h>
#include <vtkShaderProperty.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkPointData.h>
#include <vtkFloatArray.h>
#include <vtkNew.h>
#include <vtkPolyData.h>
#include <vtk_glew.h>

#include "app/offscreen.hpp"
#include "contract.hpp"
#include "offscreen_render.hpp"
#include "lighting/model.hpp"
#include "lighting/scene_json.hpp"
#include "lighting/shader.hpp"
#include "lighting/face_values_mapper.hpp"
#include "lighting/vtk_scene.hpp"
#include "meshio/generators.hpp"
#include "meshio/normals.hpp"
#include "meshio/read.hpp"
#include "meshio/write.hpp"

using namespace meshlit;

namespace {

// Corners of a hexagon of radius 1 about the z axis, counter-clockwise seen from +z, their z
// alternating +-0.3 (so the fan triangles (0,1,2), (0,2,3), ... tilt different ways).
std::vector<std::array<double, 3>> hexagon() {
  std::vector<std::array<double, 3>> p;
  for (int i = 0; i < 6; ++i) {
    const double a = contract::rad(60.0 * i + 10);
    p.push_back({std::cos(a), 0.8 * std::sin(a), i % 2 ? -0.3 : 0.3});
  }
  return p;
}

// Newell's method, written out: n_x = sum (y_i - y_j)(z_i + z_j) over edges i -> j, and so on.
glm::dvec3 newell(const std::vector<std::array<double, 3>>& p) {
  glm::dvec3 n(0);
  for (std::size_t i = 0; i < p.size(); ++i) {
    const auto& a = p[i];
    const auto& b = p[(i + 1) % p.size()];
    n.x += (a[1] - b[1]) * (a[2] + b[2]);
    n.y += (a[2] - b[2]) * (a[0] + b[0]);
    n.z += (a[0] - b[0]) * (a[1] + b[1]);
  }
  return n;
}

// "cross": (p1 - p0) x (p2 - p0).
glm::dvec3 first_three(const std::vector<std::array<double, 3>>& p) {
  const glm::dvec3 p0(p[0][0], p[0][1], p[0][2]), p1(p[1][0], p[1][1], p[1][2]),
      p2(p[2][0], p[2][1], p[2][2]);
  return glm::cross(p1 - p0, p2 - p0);
}

Scene scene_of(const std::string& extra_json) {
  nlohmann::json scene = nlohmann::json::parse(R"({"size": [160, 120], "shading": "flat",
      "background": [0, 0, 0],
      "camera": {"position": [0, 0, 5], "focal_point": [0, 0, 0], "view_up": [0, 1, 0]},
      "lights": [{"position": [0.6, 0.4, 1.0, 1]}],
      "material": {"diffuse": [0.6, 0.45, 0.3, 1], "specular": [0.4, 0.4, 0.4, 1], "shininess": 12}})");
  const nlohmann::json extra = nlohmann::json::parse("{" + extra_json + "}");
  for (auto& [key, value] : extra.items()) scene[key] = value;
  return parse_scene(scene.dump(), "flat test scene");
}

struct Result {
  std::map<int, int> colours;  // packed RGB -> pixels, background left out
  glm::ivec3 want{0};
  bool back = false;  // the side the prediction lit
};

// `sliver_first`: a triangle of zero area, two of its corners at one point (three vertices of
// their own, beside the hexagon), comes before the hexagon in the face list. It covers no
// pixel, and must not move the hexagon's values to another triangle.
Result render_hexagon(const Scene& s, bool sliver_first = false) {
  const std::vector<std::array<double, 3>> corners = hexagon();
  std::vector<std::array<double, 3>> mesh_points = corners;
  std::vector<std::vector<int>> faces = {{0, 1, 2, 3, 4, 5}};
  if (sliver_first) {
    mesh_points.push_back({0.2, 0.1, 0.0});
    mesh_points.push_back({0.2, 0.1, 0.0});
    mesh_points.push_back({0.5, -0.2, 0.1});
    faces.insert(faces.begin(), {6, 7, 8});
  }
  const LoadedMesh mesh = mesh_from_polygons(mesh_points, faces, "hexagon");
  // Lit once per triangle and lit per fragment: the same image to the byte, and the
  // prediction below holds for both.
  const test::Rendered r = test::render_offscreen(mesh, s, FlatLighting::per_triangle);
  const test::Rendered f = test::render_offscreen(mesh, s, FlatLighting::per_fragment);
  std::size_t differ = 0;
  for (std::size_t i = 0; i < r.rgb.size(); ++i) differ += r.rgb[i] != f.rgb[i];
  EXPECT_EQ(differ, 0u) << "bytes differ between flat lit per triangle and per fragment";
  if (differ) {
    const std::string dir = ::testing::TempDir();
    test::write_rgb_png(dir + "flat-per-triangle.png", r.rgb, s.width, s.height);
    test::write_rgb_png(dir + "flat-per-fragment.png", f.rgb, s.width, s.height);
    ADD_FAILURE() << "images in " << dir << "flat-per-{triangle,fragment}.png";
  }

  glm::dvec3 centroid(0);
  std::vector<contract::V3> points;
  for (const auto& c : corners) {
    centroid += glm::dvec3(c[0], c[1], c[2]) / double(corners.size());
    points.push_back({c[0], c[1], c[2]});
  }
  const glm::dmat4 model = contract::model(s.transform);
  if (sliver_first) points.push_back({0.5, -0.2, 0.1});  // the bounds the camera frames
  const glm::dmat4 view = contract::view(contract::camera(s, points));
  const glm::dmat4 mv = view * model;
  const glm::dvec3 p = glm::dvec3(mv * glm::dvec4(centroid, 1));
  const glm::dvec3 face =
      s.normals.face == FaceNormalSource::cross ? first_three(corners) : newell(corners);
  const glm::dvec3 n = contract::unit(glm::transpose(glm::inverse(glm::dmat3(mv))) * face);
  // The fan's triangles all face as the polygon does here (the camera is on its axis), and
  // with the normal through the inverse transpose a mirror's swapped winding cancels out:
  // the polygon faces the eye when its normal does.
  Result out;
  out.back = s.two_sided && glm::dot(n, -p) <= 0;
  const Material front = resolve(Material{}, s.material), back = resolve(front, s.back_material);
  const Shade sh = shade(p, out.back ? -n : n, out.back ? back : front, s.global_ambient,
                         contract::eye_lights(s.lights, view, model), s.specular);
  for (int k = 0; k < 3; ++k) out.want[k] = int(std::lround(sh.colour[k] * 255));
  for (std::size_t i = 0; i + 2 < r.rgb.size(); i += 3) {
    const int c = r.rgb[i] << 16 | r.rgb[i + 1] << 8 | r.rgb[i + 2];
    if (c != 0) ++out.colours[c];
  }
  return out;
}

void expect_one_colour(const Result& r) {
  ASSERT_FALSE(r.colours.empty()) << "the polygon is not in the image";
  std::string seen;
  int pixels = 0;
  for (const auto& [c, count] : r.colours) {
    seen += " (" + std::to_string(c >> 16) + "," + std::to_string((c >> 8) & 255) + "," +
            std::to_string(c & 255) + ")x" + std::to_string(count);
    pixels += count;
  }
  EXPECT_GT(pixels, 2000) << "the polygon covers too little of the image";
  EXPECT_EQ(r.colours.size(), 1u) << "colours over the polygon:" << seen;
  const int got = r.colours.rbegin()->first;  // the largest packed value, if several
  const glm::ivec3 g(got >> 16, (got >> 8) & 255, got & 255);
  for (int k = 0; k < 3; ++k)
    EXPECT_NEAR(g[k], r.want[k], 2) << "channel " << k << "; predicted (" << r.want.r << ","
                                    << r.want.g << "," << r.want.b << "), rendered" << seen;
}

}  // namespace

TEST(FlatPolygon, fanGetsOneColourLitAtTheCentroidWithNewellsNormal) {
  const Result r = render_hexagon(scene_of(""));
  EXPECT_FALSE(r.back);
  expect_one_colour(r);
}

// VTK's own index buffer leaves out a triangle two of whose corners lie at one point, which
// renumbered gl_PrimitiveID after it: the hexagon's first fan triangle took the sliver's
// values (a face after a sliver in a real mesh was lit with its neighbour's normal).
TEST(FlatPolygon, aSliverBeforeItMovesNoValuesToAnotherTriangle) {
  expect_one_colour(render_hexagon(scene_of(""), true));
}

TEST(FlatPolygon, crossNormalIsTheFirstTrianglesForTheWholeFan) {
  const Result r = render_hexagon(scene_of(R"("normals": {"face": "cross"})"));
  expect_one_colour(r);
}

TEST(FlatPolygon, directionalLightWithoutHighlightNeedsNoCentroid) {
  // The shader reads no position for this scene (no point light, no highlight): the colour
  // still comes from the face normal alone.
  const Result r = render_hexagon(scene_of(
      R"("lights": [{"position": [0.3, 0.5, 1, 0]}], "material": {"diffuse": [0.9, 0.5, 0.2, 1]})"));
  expect_one_colour(r);
}

TEST(FlatPolygon, seenFromBehindTwoSidedUsesTheNegatedNormalAndBackMaterial) {
  const Result r = render_hexagon(scene_of(
      R"("two_sided": true, "camera": {"position": [0, 0, -5], "focal_point": [0, 0, 0], "view_up": [0, 1, 0]},
         "lights": [{"position": [-0.5, 0.4, -1.2, 1]}],
         "back_material": {"diffuse": [0.2, 0.4, 1, 1], "specular": [0.3, 0.3, 0.3, 1]})"));
  EXPECT_TRUE(r.back);
  expect_one_colour(r);
}

TEST(FlatPolygon, seenFromBehindOneSidedIsLitWithItsOwnNormal) {
  const Result r = render_hexagon(scene_of(
      R"("camera": {"position": [0, 0, -5], "focal_point": [0, 0, 0], "view_up": [0, 1, 0]},
         "global_ambient": [0.3, 0.3, 0.3, 1], "lights": [{"position": [0.5, 0.4, 1.5, 1]}])"));
  EXPECT_FALSE(r.back);
  expect_one_colour(r);
}

TEST(FlatPolygon, mirroredTwoSidedKeepsItsOutsideTheFront) {
  // det M < 0 turns the screen winding round; the contract turns it back.
  const Result r = render_hexagon(scene_of(
      R"("two_sided": true, "transform": [{"scale": [-1, 1, 1]}],
         "back_material": {"diffuse": [0, 1, 0, 1]})"));
  EXPECT_FALSE(r.back);
  expect_one_colour(r);
}

TEST(FlatPolygon, mirroredSeenFromBehindTwoSidedIsTheBack) {
  const Result r = render_hexagon(scene_of(
      R"("two_sided": true, "transform": [{"scale": [-1, 1, 1]}],
         "camera": {"position": [0, 0, -5], "focal_point": [0, 0, 0], "view_up": [0, 1, 0]},
         "lights": [{"position": [0.5, -0.4, -1.2, 1]}],
         "back_material": {"diffuse": [0.1, 1, 0.3, 1]})"));
  EXPECT_TRUE(r.back);
  expect_one_colour(r);
}

// ---------------------------------------------------------------- no work the mode does not need

namespace {

LoadedMesh cube() {
  std::vector<std::array<double, 3>> p;
  for (int i = 0; i < 8; ++i) p.push_back({double(i & 1), double((i >> 1) & 1), double(i >> 2)});
  return mesh_from_polygons(
      p, {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}},
      "cube");
}

struct Program {
  std::string vs, gs, fs;
  std::vector<std::string> uniforms;
};

Program program_for(const Scene& s) {
  OffscreenContext context(s.width, s.height);
  SceneView view;
  context.window()->AddRenderer(view.renderer());
  const Material m = resolve(Material{}, s.material);
  view.set_mesh(cube(), s);
  view.set_scene(s, m, m, true);
  context.window()->Render();
  return {view.vertex_source(), view.geometry_source(), view.fragment_source(),
          view.active_uniforms()};
}

bool contains(const std::string& s, const char* x) {
  return s.find(x) != std::string::npos;
}
bool active(const Program& p, const char* name) {
  return std::find(p.uniforms.begin(), p.uniforms.end(), name) != p.uniforms.end();
}

}  // namespace

TEST(FlatMesh, drawsTheFilesVerticesOnceWithoutVertexNormals) {
  // 8 vertices, 6 quads: 8 points drawn (not 24 corners), 12 triangles, no point normals, and
  // one entry of face values per triangle.
  SceneView view;
  view.set_mesh(cube(), scene_of(""));
  vtkPolyData* drawn = view.const_actor_input();
  EXPECT_EQ(drawn->GetNumberOfPoints(), 8);
  EXPECT_EQ(drawn->GetNumberOfCells(), 12);
  EXPECT_EQ(drawn->GetPointData()->GetNormals(), nullptr);
  EXPECT_EQ(drawn->GetPointData()->GetNumberOfArrays(), 0);
}

TEST(FlatShader, directionalMatteLightsOncePerTriangleFromTheNormalOnly) {
  const Program p = program_for(scene_of(
      R"("lights": [{"position": [0.3, 0.5, 1, 0]}], "material": {"specular": [0, 0, 0, 1]})"));
  EXPECT_TRUE(contains(p.gs, "meshlitFaceNormal(gl_PrimitiveIDIn)"));
  EXPECT_TRUE(contains(p.gs, "meshlitShadeFront"));  // lit in the geometry shader, only there
  EXPECT_FALSE(contains(p.vs + p.fs, "meshlitShadeFront"));
  for (const char* absent : {"meshlitFaceCentroidOffset", "normalMC"})
    EXPECT_FALSE(contains(p.vs + p.gs + p.fs, absent)) << absent;
  EXPECT_TRUE(active(p, "meshlitFaceValues"));
  EXPECT_TRUE(active(p, "meshlitNormalMatrix"));
  EXPECT_FALSE(active(p, "meshlitModelViewLinear"));
}

TEST(FlatShader, pointLightFetchesTheCentroidToo) {
  const Program p = program_for(scene_of(""));
  EXPECT_TRUE(contains(p.gs, "meshlitFaceCentroidOffset(gl_PrimitiveIDIn)"));
  EXPECT_FALSE(contains(p.vs, "normalMC"));
  EXPECT_TRUE(active(p, "meshlitModelViewLinear"));
}

TEST(FlatShader, otherModesHaveNoGeometryStage) {
  for (const char* shading : {R"("shading": "gouraud")", R"("shading": "phong")"}) {
    const Program p = program_for(scene_of(shading));
    EXPECT_TRUE(p.gs.empty()) << shading;
  }
}

// Two texels a triangle: the GL's texture-buffer size halves into the triangles flat can draw,
// llvmpipe's 2^27 where no context reports one. On this OSMesa context the limit is the GL's
// own, and far above a million-face mesh.
TEST(FlatMesh, triangleLimitIsHalfTheTextureBuffer) {
  EXPECT_EQ(flat_triangle_limit(1ll << 27), std::size_t(1) << 26);
  EXPECT_EQ(flat_triangle_limit(65536), 32768u);
  EXPECT_EQ(flat_triangle_limit(0), std::size_t(1) << 26);
  OffscreenContext context(8, 8);
  GLint texels = 0;
  glGetIntegerv(GL_MAX_TEXTURE_BUFFER_SIZE, &texels);
  EXPECT_GE(texels, 65536) << "below the GL 3.2 minimum";
  EXPECT_GE(flat_triangle_limit(texels), std::size_t(2000000));
}

// The centroid offset is taken relative to the face's first vertex, so a face 1e15 from the
// origin keeps it to float's precision: (1/3, 1/3, 0) for this triangle, where adding it to the
// first vertex and subtracting again would round it to a multiple of 0.125.
TEST(FlatMesh, centroidOffsetKeepsItsPrecisionFarFromTheOrigin) {
  const LoadedMesh m = mesh_from_polygons({{1e15, 0, 0}, {1e15 + 1, 0, 0}, {1e15, 1, 0}},
                                          {{0, 1, 2}}, "far");
  const FaceTable t = face_table(m);
  std::vector<Vec3d> normals;
  compute_face_normals<double>(t, FaceNormalMethod::newell, normals);
  vtkNew<vtkFloatArray> values;
  fill_face_values(t, normals, values);
  ASSERT_EQ(values->GetNumberOfTuples(), 1);
  EXPECT_EQ(values->GetValue(2), 1.f);  // the normal, +z
  EXPECT_EQ(values->GetValue(4), float(1.0 / 3));
  EXPECT_EQ(values->GetValue(5), float(1.0 / 3));
  EXPECT_EQ(values->GetValue(6), 0.f);
}

// The app's probe shows the reference where the mode lights: in flat shading the face's
// centroid, so at every probed pixel of the hexagon its colour is the pixel's (the point light
// close by, so that the picked point itself would be lit differently).
TEST(FlatProbe, theReferenceIsTheFacesColourAtEveryPixel) {
  const Scene s = scene_of(R"("lights": [{"position": [0.6, 0.4, 0.8, 1]}])");
  const LoadedMesh mesh = mesh_from_polygons(hexagon(), {{0, 1, 2, 3, 4, 5}}, "hexagon");
  test::OffscreenScene drawn(mesh, s);
  int probed = 0, worst = 0;
  for (int y = 20; y < 100; y += 10)
    for (int x = 30; x < 130; x += 10) {
      const std::optional<Probe> p = probe(drawn.view, mesh, drawn.window(), x, y);
      if (!p) continue;
      ++probed;
      for (int k = 0; k < 3; ++k)
        worst = std::max(worst, std::abs(int(std::lround(p->shade.colour[k] * 255)) - p->screen[k]));
    }
  EXPECT_GT(probed, 20);
  EXPECT_LE(worst, 2) << "the probe's reference against the pixel, largest channel difference";
}

// A point light that adds only ambient light (no diffuse or specular colour, not attenuated,
// no spot) needs neither its direction nor the lit point: flat fetches no face values and the
// shader holds no point-light code; attenuated, it needs the distance, and so the centroid.
TEST(FlatShader, anAmbientOnlyPointLightNeedsNoPointOrNormal) {
  const char* ambient_only = R"("lights": [{"position": [0.6, 0.4, 1.0, 1],
      "ambient": [0.5, 0.5, 0.5, 1], "diffuse": [0, 0, 0, 1], "specular": [0, 0, 0, 1]}])";
  const Program p = program_for(scene_of(ambient_only));
  for (const char* absent : {"meshlitPointLight(", "meshlitFaceCentroidOffset(gl_PrimitiveIDIn)",
                             "meshlitFaceNormal(gl_PrimitiveIDIn)", "float nl"})
    EXPECT_FALSE(contains(p.vs + p.gs + p.fs, absent)) << absent;
  EXPECT_FALSE(active(p, "meshlitFaceValues"));
  EXPECT_TRUE(active(p, "meshlitFrontLightAmbient"));
  const Program q = program_for(scene_of(R"("lights": [{"position": [0.6, 0.4, 1.0, 1],
      "ambient": [0.5, 0.5, 0.5, 1], "diffuse": [0, 0, 0, 1], "specular": [0, 0, 0, 1],
      "attenuation": [1, 0.5, 0]}])"));
  EXPECT_TRUE(contains(q.gs, "meshlitPointLight("));
  EXPECT_TRUE(contains(q.gs, "meshlitFaceCentroidOffset(gl_PrimitiveIDIn)"));
  // And the colour is still the ambient term: 0.5 x material ambient 0.2 + global 0.2 x 0.2.
  expect_one_colour(render_hexagon(scene_of(ambient_only)));
}

// ---------------------------------------------------------------- per triangle or per fragment

// Flat shading lights a face once per triangle (a geometry stage) or in every fragment (by
// gl_PrimitiveID): the same values through the same expression, so each face has the same
// colour to the bit. Only which of two triangles owns a pixel on their shared edge may differ
// (per fragment draws with the first vertex provoking, and llvmpipe then orders the corners
// otherwise, and a face thinner than a pixel can lose its line of pixels to a neighbour):
// every pixel that differs must show a colour one image has within a pixel of it in the
// other, and at most 2 % of the lit pixels may. Meshes of triangles, quads and a teapot's
// polygons, under point and spot lights with highlights, two sides seen, a mirror, two
// translucent sides (depth peeling), and a mesh a million units from the origin.
TEST(FlatLightingWays, bothGiveEveryFaceTheSameColour) {
  const LoadedMesh torus = as_loaded(make_surface({Surface::torus, 20, true, 2}).mesh, "torus");
  const LoadedMesh teapot =
      read_mesh_file(std::string(MESHLIT_SAMPLE_DATA) + "/meshes/teapot.obj");
  const LoadedMesh box = cube();
  const std::vector<std::pair<const char*, std::string>> scenes = {
      {"pointLightHighlight", R"("transform": [{"rotate": [40, 1, 0.5, 0]}])"},
      {"twoSidedTurning", R"("two_sided": true, "back_material": {"diffuse": [0.1, 0.7, 0.2, 1]},
          "transform": [{"rotate": [100, 0, 1, 0.2]}])"},
      {"spotAndDirectional", R"("transform": [{"rotate": [30, 1, 1, 0]}], "lights": [
          {"position": [0, 0, 3, 1], "spot": {"direction": [0, 0, -1], "cutoff": 20, "exponent": 4}},
          {"position": [1, 1, 1, 0], "diffuse": [0.2, 0.2, 0.5, 1]}])"},
      {"mirroredPhongHighlight", R"("specular": "phong",
          "transform": [{"scale": [-1, 1, 1]}, {"rotate": [30, 1, 0, 0]}])"},
      {"translucentTwoSided", R"("two_sided": true, "material": {"diffuse": [0.6, 0.45, 0.3, 0.5]},
          "back_material": {"diffuse": [0.1, 0.7, 0.2, 0.7]}, "background": [0.2, 0.2, 0.6],
          "transform": [{"rotate": [60, 1, 0.3, 0]}])"},
      {"farFromTheOrigin", R"("transform": [{"translate": [1e6, -2e6, 0]}, {"rotate": [30, 1, 0, 0]}],
          "camera": {"position": [1e6, -2e6, 5], "focal_point": [1e6, -2e6, 0], "view_up": [0, 1, 0]},
          "lights": [{"position": [1e6, -2e6, 3, 1]}])"},
  };
  for (const LoadedMesh* mesh : {&torus, &teapot, &box})
    for (const auto& [name, fields] : scenes) {
      SCOPED_TRACE(mesh->path + " " + name);
      const Scene s = scene_of(fields);
      const test::Rendered a = test::render_offscreen(*mesh, s, FlatLighting::per_triangle);
      const test::Rendered b = test::render_offscreen(*mesh, s, FlatLighting::per_fragment);
      const int w = s.width, h = s.height;
      auto at = [&](const test::Rendered& r, int x, int y) {
        const std::size_t i = 3 * (std::size_t(y) * std::size_t(w) + std::size_t(x));
        return glm::ivec3(r.rgb[i], r.rgb[i + 1], r.rgb[i + 2]);
      };
      // Whether colour c is within a pixel of (x, y) in r.
      auto near = [&](const test::Rendered& r, int x, int y, glm::ivec3 c) {
        for (int dy = -1; dy <= 1; ++dy)
          for (int dx = -1; dx <= 1; ++dx) {
            const int u = x + dx, v = y + dy;
            if (u >= 0 && v >= 0 && u < w && v < h && at(r, u, v) == c) return true;
          }
        return false;
      };
      int lit = 0, differ = 0, unexplained = 0;
      for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
          const glm::ivec3 ca = at(a, x, y), cb = at(b, x, y);
          lit += ca != glm::ivec3(0);
          if (ca == cb) continue;
          ++differ;
          unexplained += !near(a, x, y, cb) && !near(b, x, y, ca);
        }
      EXPECT_GT(lit, 500) << "too little in view";
      EXPECT_EQ(unexplained, 0) << "pixels whose colour the other image has nowhere near";
      EXPECT_LE(differ, lit / 50) << "pixels differ";
      if (unexplained || differ > lit / 50) {
        const std::string dir = ::testing::TempDir() + name;
        test::write_rgb_png(dir + "-per-triangle.png", a.rgb, w, h);
        test::write_rgb_png(dir + "-per-fragment.png", b.rgb, w, h);
        ADD_FAILURE() << "images in " << dir << "-per-{triangle,fragment}.png";
      }
    }
}

// Automatic: per fragment where the mesh has more triangles than half the image's pixels.
TEST(FlatLightingWays, automaticGoesPerFragmentPastHalfThePixels) {
  EXPECT_FALSE(flat_lit_per_fragment(9600, 160, 120));  // exactly half: per triangle
  EXPECT_TRUE(flat_lit_per_fragment(9601, 160, 120));
  EXPECT_FALSE(flat_lit_per_fragment(0, 160, 120));
  EXPECT_TRUE(flat_lit_per_fragment(1000000, 800, 600));
  EXPECT_FALSE(flat_lit_per_fragment(20000, 800, 600));
  // A torus of 40 x 20 quads, 1600 triangles: past half of 80x15, short of half of 160x120.
  const LoadedMesh torus = as_loaded(make_surface({Surface::torus, 40, false, 1}).mesh, "torus");
  for (const auto& [size, per_fragment] :
       std::vector<std::pair<const char*, bool>>{{"[80, 15]", true}, {"[160, 120]", false}}) {
    SCOPED_TRACE(size);
    const Scene s = scene_of(std::string(R"("size": )") + size);
    test::OffscreenScene drawn(torus, s);
    ASSERT_EQ(drawn.view.const_actor_input()->GetNumberOfCells(), 1600);
    EXPECT_EQ(drawn.view.plan().flat_per_fragment, per_fragment);
    EXPECT_EQ(drawn.view.geometry_source().empty(), per_fragment);
    EXPECT_EQ(contains(drawn.view.fragment_source(), "meshlitFaceNormal(gl_PrimitiveID)"),
              per_fragment);
    // Per fragment draws with the first vertex provoking, and puts GL's default back after.
    GLint provoking = 0;
    glGetIntegerv(GL_PROVOKING_VERTEX, &provoking);
    EXPECT_EQ(provoking, GL_LAST_VERTEX_CONVENTION);
  }
}

// ---------------------------------------------------------------- a program that fails

// A program the GL refuses must not take the process down: VTK 9.1's UpdateShaders
// dereferences the missing program when a mapper's first build fails (exit 139 before this).
// The mapper tries the sources in the shader cache first and draws a blank stand-in instead,
// saying so; meshlit-shot turns that into exit 4 with one line. Here the fragment shader is
// broken through VTK's own shader replacements, and a good one is drawn after it.
TEST(FailedProgram, isReportedAndDrawsNothingInsteadOfCrashing) {
  OffscreenContext context(64, 48);
  vtkGenericOpenGLRenderWindow* window = context.window();
  vtkNew<vtkRenderer> renderer;
  window->AddRenderer(renderer);
  vtkNew<vtkPolyData> poly;
  {
    vtkNew<vtkPoints> p;
    p->InsertNextPoint(-1, -1, 0);
    p->InsertNextPoint(1, -1, 0);
    p->InsertNextPoint(0, 1, 0);
    vtkNew<vtkCellArray> tri;
    const vtkIdType ids[3] = {0, 1, 2};
    tri->InsertNextCell(3, ids);
    poly->SetPoints(p);
    poly->SetPolys(tri);
  }
  vtkNew<FaceValuesMapper> mapper;
  mapper->SetInputData(poly);
  vtkNew<vtkActor> actor;
  actor->SetMapper(mapper);
  actor->GetProperty()->SetColor(1, 1, 1);
  actor->GetProperty()->LightingOff();
  renderer->AddActor(actor);
  renderer->SetBackground(0, 0, 0);
  actor->GetShaderProperty()->AddFragmentShaderReplacement("//VTK::Light::Impl", true,
                                                           "  this is not glsl;\n", false);
  window->Render();
  EXPECT_TRUE(mapper->build_failed());
  const std::vector<unsigned char> blank = read_rgb(window);
  EXPECT_EQ(std::count(blank.begin(), blank.end(), 0), std::ptrdiff_t(blank.size()))
      << "the stand-in drew something";
  actor->GetShaderProperty()->ClearAllShaderReplacements();
  window->Render();
  EXPECT_FALSE(mapper->build_failed());
  const std::vector<unsigned char> drawn = read_rgb(window);
  EXPECT_GT(std::count(drawn.begin(), drawn.end(), 255), 300) << "the good program drew nothing";
}
