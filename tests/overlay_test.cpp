// The overlays (lighting/overlays.hpp) through OSMesa, as meshlit-shot draws them: each one's
// pixels where the contract's camera (tests/contract.hpp) puts what it shows, the lit shader
// untouched, each layer built once per change.

#include <array>
#include <cmath>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkRenderer.h>
#include <glm/geometric.hpp>

#include "app/offscreen.hpp"
#include "contract.hpp"
#include "lighting/overlays.hpp"
#include "lighting/vtk_scene.hpp"
#include "meshio/info.hpp"
#include "meshio/read.hpp"
#include "offscreen_render.hpp"

using namespace meshlit;

namespace {

struct Shot {
  int w = 0, h = 0;
  std::vector<unsigned char> rgb;  // rows from the bottom
  std::string vs, fs;
  int builds = 0, rebuilds = 0;
  glm::ivec3 at(int x, int y) const {
    const std::size_t i = 3 * (std::size_t(y) * std::size_t(w) + std::size_t(x));
    return {rgb[i], rgb[i + 1], rgb[i + 2]};
  }
};

// Renders `mesh` under `s` with the overlays `f` (none: no Overlays object at all), and the
// probe's marker at `marker` (model coordinates) if given.
Shot shoot(const LoadedMesh& mesh, const Scene& s, const OverlayFlags* f, int frames = 1,
           std::optional<glm::dvec3> marker = std::nullopt) {
  OffscreenContext context(s.width, s.height);
  vtkGenericOpenGLRenderWindow* window = context.window();
  window->SetMultiSamples(0);
  SceneView view;
  window->AddRenderer(view.renderer());
  const Material front = resolve(Material{}, s.material), back = resolve(front, s.back_material);
  view.set_mesh(mesh, s);
  view.set_scene(s, front, back, true);
  std::unique_ptr<Overlays> overlays;
  if (f) {
    overlays = std::make_unique<Overlays>(view.renderer());
    overlays->set_mesh(mesh);
    overlays->set_marker(marker);
  }
  for (int k = 0; k < frames; ++k) {
    if (overlays) overlays->update(view, *f);
    window->Render();
  }
  Shot out;
  out.w = s.width;
  out.h = s.height;
  out.rgb = read_rgb(window);
  out.vs = view.vertex_source();
  out.fs = view.fragment_source();
  out.builds = view.stats().program_builds;
  out.rebuilds = overlays ? overlays->rebuilds() : 0;
  return out;
}

Scene scene(int w = 160, int h = 120) {
  Scene s;
  s.width = w;
  s.height = h;
  return s;
}

// A square grid in z = 0, [-1, 1]^2, n x n quads, facing +z.
LoadedMesh grid(int n) {
  std::vector<std::array<double, 3>> p;
  std::vector<std::vector<int>> f;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) p.push_back({-1 + 2.0 * i / n, -1 + 2.0 * j / n, 0});
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const int a = j * (n + 1) + i;
      f.push_back({a, a + 1, a + n + 2, a + n + 1});
    }
  return mesh_from_polygons(p, f, "grid");
}

double segment_distance(glm::dvec2 p, glm::dvec2 a, glm::dvec2 b) {
  const glm::dvec2 d = b - a;
  const double t = std::clamp(glm::dot(p - a, d) / glm::dot(d, d), 0.0, 1.0);
  return glm::length(p - (a + t * d));
}

bool reddish(glm::ivec3 c) { return c.r > 200 && c.g < 90 && c.b < 90; }
bool cyan(glm::ivec3 c) { return c == glm::ivec3(0, 230, 255); }
bool dark(glm::ivec3 c) { return c.r < 40 && c.g < 40 && c.b < 40; }

void save_on_failure(const Shot& s, const std::string& name) {
  if (::testing::Test::HasFailure())
    test::write_rgb_png(name + ".png", s.rgb, s.w, s.h);
}

}  // namespace

TEST(OverlayParse, namesBackgroundAndErrors) {
  OverlayFlags f;
  EXPECT_EQ(parse_overlay_list("", f), "");
  EXPECT_EQ(parse_overlay_list(
                "wireframe,vertex-normals,face-normals,lights,suspects,boundary,non-manifold,"
                "flipped,components",
                f),
            "");
  EXPECT_TRUE(f.wireframe && f.vertex_normals && f.face_normals && f.lights && f.suspect_faces &&
              f.boundary && f.non_manifold && f.flipped && f.components);
  EXPECT_NE(parse_overlay_list("boundary,bogus", f).find("unknown overlay 'bogus'"),
            std::string::npos);
  EXPECT_NE(parse_overlay_list("wireframe,", f), "");
  Rgb c(9);
  EXPECT_EQ(parse_background("0.2,0.4,1", c), "");
  EXPECT_EQ(c, Rgb(0.2, 0.4, 1));
  for (const char* bad : {"", "1,2,3", "nan,0,0", "0,0", "0,0,0,0", " 0,0,0", "0,0,-0.1", "a,b,c",
                          "inf,0,0", "0,0,0x"})
    EXPECT_NE(parse_background(bad, c), "") << bad;
}

TEST(OverlayShader, everyOverlayLeavesTheLitProgramAsItWas) {
  const LoadedMesh mesh = grid(4);
  Scene s = scene();
  const Shot plain = shoot(mesh, s, nullptr);
  OverlayFlags all;
  ASSERT_EQ(parse_overlay_list("wireframe,vertex-normals,face-normals,lights,suspects,boundary,"
                               "non-manifold,flipped,components",
                               all),
            "");
  const Shot over = shoot(mesh, s, &all, 3, glm::dvec3(0.3, 0.2, 0));  // and the probe's marker
  EXPECT_EQ(over.vs, plain.vs);
  EXPECT_EQ(over.fs, plain.fs);
  EXPECT_EQ(over.builds, plain.builds);
  EXPECT_NE(over.rgb, plain.rgb);  // they were drawn
  // And the lit program built again without overlays, after them, is still the same.
  const Shot after = shoot(mesh, s, nullptr);
  EXPECT_EQ(after.fs, plain.fs);
}

TEST(OverlayRebuild, eachLayerBuiltOncePerChange) {
  const LoadedMesh mesh = grid(4);
  Scene s = scene();
  OffscreenContext context(s.width, s.height);
  vtkGenericOpenGLRenderWindow* window = context.window();
  SceneView view;
  window->AddRenderer(view.renderer());
  const Material front = resolve(Material{}, s.material);
  view.set_mesh(mesh, s);
  view.set_scene(s, front, front, true);
  Overlays o(view.renderer());
  o.set_mesh(mesh);
  OverlayFlags f;
  f.wireframe = f.boundary = f.face_normals = f.lights = true;
  for (int k = 0; k < 5; ++k) {
    o.update(view, f);
    window->Render();
  }
  EXPECT_EQ(o.rebuilds(), 4);  // four layers, once each over five frames
  f.glyph_scale = 0.1;         // only the face normals depend on it
  o.update(view, f);
  EXPECT_EQ(o.rebuilds(), 5);
  f.components = true;  // a new layer is built when first shown
  o.update(view, f);
  o.update(view, f);
  EXPECT_EQ(o.rebuilds(), 6);
  o.set_mesh(mesh);  // a new mesh: every shown layer again
  o.update(view, f);
  EXPECT_EQ(o.rebuilds(), 11);
  Scene moved = s;  // the model matrix moves every mesh layer (the lights' markers too)
  moved.transform.push_back({TransformStep::Kind::translate, {0.1, 0, 0, 0}});
  view.set_scene(moved, front, front, true);
  o.update(view, f);
  EXPECT_EQ(o.rebuilds(), 16);
}

// The probe's marker: a cross in its colour, centred on the point, its arms kMarkerScale x the
// diagonal; none once taken away.
TEST(OverlayImage, markerIsASmallCrossOnThePoint) {
  const LoadedMesh mesh = grid(4);
  const Scene s = scene();
  OverlayFlags none;
  const glm::dvec3 point(0.3, -0.4, 0);
  const Shot shot = shoot(mesh, s, &none, 1, point);
  const contract::Camera cam = contract::camera(s, test::points_of(mesh.mesh));
  const glm::dvec2 centre = contract::project(cam, s.width, s.height, point);
  const double arm = kMarkerScale * 2 * std::sqrt(2.0);  // the grid's diagonal is 2 sqrt 2
  const double reach = glm::length(contract::project(cam, s.width, s.height, point + glm::dvec3(arm, 0, 0)) - centre);
  const glm::ivec3 magenta(255 * kMarkerRgb[0], 255 * kMarkerRgb[1], 255 * kMarkerRgb[2]);
  int on = 0, near_centre = 0;
  for (int y = 0; y < shot.h; ++y)
    for (int x = 0; x < shot.w; ++x) {
      if (shot.at(x, y) != magenta) continue;
      ++on;
      const double d = glm::length(glm::dvec2(x + 0.5, y + 0.5) - centre);
      EXPECT_LE(d, reach + 2.5) << "marker pixel " << x << "," << y << " away from the point";
      near_centre += d <= 2;
    }
  EXPECT_GT(on, 4 * reach);  // both arms in the grid's plane, 3 pixels wide
  EXPECT_GT(near_centre, 0);
  save_on_failure(shot, "overlay-marker");
  const Shot gone = shoot(mesh, s, &none, 1, std::nullopt);
  for (int y = 0; y < gone.h; ++y)
    for (int x = 0; x < gone.w; ++x) ASSERT_NE(gone.at(x, y), magenta) << x << "," << y;
}

TEST(OverlayImage, boundaryExactlyAlongAnOpenGridsBorder) {
  const LoadedMesh mesh = grid(8);
  const Scene s = scene();
  OverlayFlags f;
  f.boundary = true;
  const Shot shot = shoot(mesh, s, &f);
  const contract::Camera cam = contract::camera(s, test::points_of(mesh.mesh));
  std::vector<glm::dvec2> corner;
  for (const contract::V3 c : {contract::V3(-1, -1, 0), contract::V3(1, -1, 0),
                               contract::V3(1, 1, 0), contract::V3(-1, 1, 0)})
    corner.push_back(contract::project(cam, s.width, s.height, c));
  auto to_border = [&](glm::dvec2 p) {
    double d = 1e300;
    for (int k = 0; k < 4; ++k) d = std::min(d, segment_distance(p, corner[k], corner[(k + 1) % 4]));
    return d;
  };
  int red = 0;
  for (int y = 0; y < shot.h; ++y)
    for (int x = 0; x < shot.w; ++x) {
      const double d = to_border({x + 0.5, y + 0.5});
      if (reddish(shot.at(x, y))) {
        ++red;
        EXPECT_LE(d, 2.5) << "boundary pixel " << x << "," << y << " off the border";
      } else if (d < 0.75) {  // a border pixel: a boundary pixel is there or beside it
        bool beside = false;
        for (int dy = -1; dy <= 1; ++dy)
          for (int dx = -1; dx <= 1; ++dx)
            beside = beside || reddish(shot.at(std::clamp(x + dx, 0, shot.w - 1),
                                               std::clamp(y + dy, 0, shot.h - 1)));
        EXPECT_TRUE(beside) << "no boundary pixel on the border at " << x << "," << y;
      }
    }
  EXPECT_GT(red, 4 * 60);
  save_on_failure(shot, "overlay-boundary");
}

TEST(OverlayImage, flippedMarksExactlyTheReversedFacesOfTheBox) {
  const LoadedMesh mesh =
      read_mesh_file(std::string(MESHLIT_TEST_DATA) + "/fix_cube_inconsistent_winding.obj");
  const MeshTopology topo = mesh_topology(mesh);
  std::set<std::uint32_t> file_faces;
  for (std::uint32_t face : topo.flipped_faces) file_faces.insert(mesh.file_face[face]);
  EXPECT_EQ(file_faces, (std::set<std::uint32_t>{1, 5}));  // the +z and +x faces
  OverlayFlags f;
  f.flipped = true;
  // Seen from each side: the +z (front) and +x (right) faces are marked, every pixel of them;
  // the -z (back) and -x (left) faces not at all.
  struct Side {
    Camera::View view;
    bool marked;
    std::array<contract::V3, 4> face;
  };
  for (const Side& side :
       {Side{Camera::View::front, true, {{{0, 0, 4}, {1, 0, 4}, {1, 2, 4}, {0, 2, 4}}}},
        Side{Camera::View::right, true, {{{1, 0, 0}, {1, 2, 0}, {1, 2, 4}, {1, 0, 4}}}},
        Side{Camera::View::back, false, {{{0, 0, 0}, {1, 0, 0}, {1, 2, 0}, {0, 2, 0}}}},
        Side{Camera::View::left, false, {{{0, 0, 0}, {0, 2, 0}, {0, 2, 4}, {0, 0, 4}}}}}) {
    Scene s = scene();
    s.camera.view = side.view;
    const Shot shot = shoot(mesh, s, &f);
    const contract::Camera cam = contract::camera(s, test::points_of(mesh.mesh));
    glm::dvec2 lo(1e300), hi(-1e300);
    for (const contract::V3& c : side.face) {
      const glm::dvec2 p = contract::project(cam, s.width, s.height, c);
      lo = glm::min(lo, p), hi = glm::max(hi, p);
    }
    int marked = 0;
    for (int y = 0; y < shot.h; ++y)
      for (int x = 0; x < shot.w; ++x) {
        const glm::dvec2 p(x + 0.5, y + 0.5);
        const bool inside = p.x > lo.x + 1 && p.x < hi.x - 1 && p.y > lo.y + 1 && p.y < hi.y - 1;
        const bool near = p.x > lo.x - 1 && p.x < hi.x + 1 && p.y > lo.y - 1 && p.y < hi.y + 1;
        const bool c = cyan(shot.at(x, y));
        marked += c;
        if (side.marked && inside) {
          EXPECT_TRUE(c) << int(side.view) << ": " << x << "," << y;
        }
        if (c) {
          EXPECT_TRUE(side.marked && near) << int(side.view) << ": " << x << "," << y;
        }
      }
    if (side.marked) {
      EXPECT_GT(marked, 500);
    }
    save_on_failure(shot, "overlay-flipped-" + std::to_string(int(side.view)));
  }
}

TEST(OverlayImage, componentsEachInTheirOwnColour) {
  // Three unit squares apart in z = 0, one component each.
  std::vector<std::array<double, 3>> p;
  std::vector<std::vector<int>> faces;
  for (int k = 0; k < 3; ++k) {
    const double x = -3.5 + 2.5 * k;
    const int b = int(p.size());
    for (const auto& q : {std::array<double, 3>{x, -1, 0}, {x + 2, -1, 0}, {x + 2, 1, 0}, {x, 1, 0}})
      p.push_back(q);
    faces.push_back({b, b + 1, b + 2});
    faces.push_back({b, b + 2, b + 3});
  }
  const LoadedMesh mesh = mesh_from_polygons(p, faces, "three");
  EXPECT_EQ(mesh_topology(mesh).components, 3u);
  const Scene s = scene();
  OverlayFlags f;
  f.components = true;
  const Shot shot = shoot(mesh, s, &f);
  const contract::Camera cam = contract::camera(s, test::points_of(mesh.mesh));
  std::set<std::array<int, 3>> colours;
  for (int k = 0; k < 3; ++k) {
    // Every pixel well inside square k has one colour; the three colours differ.
    const glm::dvec2 a = contract::project(cam, s.width, s.height, {-3.5 + 2.5 * k, -1, 0});
    const glm::dvec2 b = contract::project(cam, s.width, s.height, {-1.5 + 2.5 * k, 1, 0});
    std::set<std::array<int, 3>> inside;
    for (int y = int(a.y) + 2; y < int(b.y) - 1; ++y)
      for (int x = int(a.x) + 2; x < int(b.x) - 1; ++x) {
        const glm::ivec3 c = shot.at(x, y);
        inside.insert({c.r, c.g, c.b});
      }
    EXPECT_EQ(inside.size(), 1u) << "square " << k;
    if (!inside.empty()) colours.insert(*inside.begin());
  }
  EXPECT_EQ(colours.size(), 3u);
  const glm::ivec3 bg = shot.at(1, 1);
  EXPECT_EQ(colours.count({bg.r, bg.g, bg.b}), 0u);
  save_on_failure(shot, "overlay-components");
}

TEST(OverlayImage, wireframeDrawsTheQuadsOwnEdgesOnly) {
  const LoadedMesh mesh = grid(4);
  const Scene s = scene();
  OverlayFlags f;
  f.wireframe = true;
  const Shot shot = shoot(mesh, s, &f);
  const Shot plain = shoot(mesh, s, nullptr);
  const contract::Camera cam = contract::camera(s, test::points_of(mesh.mesh));
  auto near_dark = [&](glm::dvec2 p) {
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx)
        if (dark(shot.at(int(p.x) + dx, int(p.y) + dy))) return true;
    return false;
  };
  for (int j = 0; j < 4; ++j)
    for (int i = 0; i < 4; ++i) {
      const double x0 = -1 + 0.5 * i, y0 = -1 + 0.5 * j;
      // Each quad's four edges are drawn (their midpoints), its diagonals are not.
      for (const contract::V3 mid : {contract::V3(x0 + 0.25, y0, 0), contract::V3(x0, y0 + 0.25, 0),
                                     contract::V3(x0 + 0.25, y0 + 0.5, 0),
                                     contract::V3(x0 + 0.5, y0 + 0.25, 0)})
        EXPECT_TRUE(near_dark(contract::project(cam, s.width, s.height, mid)))
            << "edge at " << mid.x << "," << mid.y;
      for (const contract::V3 diag : {contract::V3(x0 + 0.125, y0 + 0.125, 0),
                                      contract::V3(x0 + 0.375, y0 + 0.125, 0)}) {
        const glm::dvec2 q = contract::project(cam, s.width, s.height, diag);
        EXPECT_EQ(shot.at(int(q.x), int(q.y)), plain.at(int(q.x), int(q.y)))
            << "inside quad " << i << "," << j;
      }
    }
  save_on_failure(shot, "overlay-wireframe");
}

TEST(OverlayImage, normalsLightsSuspectsAndNonManifoldDraw) {
  // Each of the other overlays changes the image of a grid (lights: a point light's marker in
  // view), and only where it draws: the background corner stays.
  const LoadedMesh mesh = grid(4);
  Scene s = scene();
  Light l;
  l.position = {0.5, 0.5, 1.5, 1};
  l.frame = LightFrame::world;
  s.lights = {l};
  const Shot plain = shoot(mesh, s, nullptr);
  for (const char* name : {"vertex-normals", "face-normals", "lights"}) {
    OverlayFlags f;
    ASSERT_EQ(parse_overlay_list(name, f), "");
    f.glyph_scale = 0.2;
    const Shot shot = shoot(mesh, s, &f);
    EXPECT_NE(shot.rgb, plain.rgb) << name;
    EXPECT_EQ(shot.at(0, 0), plain.at(0, 0)) << name;
  }
}

TEST(OverlayImage, backgroundIsTheGivenColour) {
  const LoadedMesh mesh = grid(2);
  Scene s = scene();
  ASSERT_EQ(parse_background("0.2,0.4,0.6", s.background), "");
  const Shot shot = shoot(mesh, s, nullptr);
  EXPECT_EQ(shot.at(0, 0), glm::ivec3(51, 102, 153));
  EXPECT_EQ(shot.at(shot.w - 1, shot.h - 1), glm::ivec3(51, 102, 153));
}

TEST(OverlayImage, nonManifoldEdgeOfAFin) {
  // Two quads in z = 0 and a third standing on their shared edge x = 0: that edge (three
  // faces) is drawn, seen from the front as a vertical line, and nothing else is.
  const std::vector<std::array<double, 3>> p = {{-1, -1, 0}, {0, -1, 0}, {0, 1, 0}, {-1, 1, 0},
                                                {1, -1, 0},  {1, 1, 0},  {0, -1, 1}, {0, 1, 1}};
  const LoadedMesh mesh =
      mesh_from_polygons(p, {{0, 1, 2, 3}, {1, 4, 5, 2}, {1, 6, 7, 2}}, "fin");
  const MeshTopology topo = mesh_topology(mesh);
  ASSERT_EQ(topo.non_manifold_edges.size(), 1u);
  EXPECT_EQ(topo.non_manifold_edges[0], (MeshTopology::Edge{1, 2}));
  const Scene s = scene();
  OverlayFlags f;
  f.non_manifold = true;
  const Shot shot = shoot(mesh, s, &f);
  const contract::Camera cam = contract::camera(s, test::points_of(mesh.mesh));
  const glm::dvec2 a = contract::project(cam, s.width, s.height, {0, -1, 0}),
                   b = contract::project(cam, s.width, s.height, {0, 1, 0});
  auto orange = [](glm::ivec3 c) { return c.r > 200 && c.g > 80 && c.g < 150 && c.b < 50; };
  int n = 0;
  for (int y = 0; y < shot.h; ++y)
    for (int x = 0; x < shot.w; ++x)
      if (orange(shot.at(x, y))) {
        ++n;
        EXPECT_LE(segment_distance({x + 0.5, y + 0.5}, a, b), 2.5) << x << "," << y;
      }
  EXPECT_GT(n, int(0.8 * glm::length(b - a)));
  save_on_failure(shot, "overlay-non-manifold");
}
