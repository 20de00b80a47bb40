// The independent check: the Gouraud + Blinn scenes also drawn by Mesa's own fixed-function
// lighting (glLight, glMaterial in an OSMesa compatibility-profile context). Nothing comes from
// meshlit's own geometry: the camera is the contract's (contract.hpp), through glFrustum and
// its view matrix; each light is given to glLightfv in its own frame under GL's modelview
// stack (I for camera lights, V for world ones, V·M for object ones), so GL takes it to eye
// coordinates; the vertex normals are contract.hpp's uniform mean. A misreading shared by the GLSL
// and the CPU reference would still show here. Spots stay below 90 degrees (GL clamps the spot
// cosine first, which the contract does not). Metric, over pixels covered in both images with
// their 3x3 neighbourhood (the silhouette excluded): mean channel difference <= 1/255, largest
// <= 3/255; a failure writes both images and the difference into the test's temporary folder.

#include <GL/gl.h>

#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <vtkCamera.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPNGWriter.h>
#include <vtkPointData.h>
#include <vtkRenderer.h>
#include <vtkUnsignedCharArray.h>
#include <vtkWindowToImageFilter.h>
#include <glm/gtc/type_ptr.hpp>
#include <glm/trigonometric.hpp>

#include "app/offscreen.hpp"
#include "contract.hpp"
#include "offscreen_render.hpp"
#include "image_compare.hpp"
#include "lighting/model.hpp"
#include "lighting/scene_json.hpp"
#include "lighting/vtk_scene.hpp"
#include "meshio/generators.hpp"
#include "meshio/normals.hpp"
#include "meshio/write.hpp"

using namespace meshlit;

namespace {

void gl_colour(GLenum face, GLenum what, const Rgba& c) {
  const GLfloat v[4] = {float(c.r), float(c.g), float(c.b), float(c.a)};
  glMaterialfv(face, what, v);
}

std::vector<unsigned char> fixed_function(const LoadedMesh& mesh, const Scene& s) {
  std::vector<contract::V3> points;
  std::vector<std::vector<int>> faces;
  for (auto v : mesh.mesh.vertices())
    points.push_back({mesh.mesh.point(v)[0], mesh.mesh.point(v)[1], mesh.mesh.point(v)[2]});
  for (auto f : mesh.mesh.faces()) {
    faces.emplace_back();
    for (auto v : mesh.mesh.fv_range(f)) faces.back().push_back(v.idx());
  }
  const contract::Camera cam = contract::camera(s, points);
  const double near = 0.5, far = 50;  // the unit sphere is 2.5 to 8 from the eye here
  OffscreenContext context(s.width, s.height, true);
  glViewport(0, 0, s.width, s.height);
  glClearColor(float(s.background.r), float(s.background.g), float(s.background.b), 1);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  glEnable(GL_DEPTH_TEST);
  glMatrixMode(GL_PROJECTION);
  glLoadIdentity();
  const double top = near * std::tan(glm::radians(cam.angle) / 2),
               right = top * s.width / s.height;
  glFrustum(-right, right, -top, top, near, far);
  glMatrixMode(GL_MODELVIEW);
  const glm::dmat4 view = contract::view(cam), model = contract::model(s.transform);
  glEnable(GL_LIGHTING);
  glLightModeli(GL_LIGHT_MODEL_LOCAL_VIEWER, GL_TRUE);
  glLightModeli(GL_LIGHT_MODEL_TWO_SIDE, GL_FALSE);
  const GLfloat ga[4] = {float(s.global_ambient.r), float(s.global_ambient.g),
                         float(s.global_ambient.b), 1};
  glLightModelfv(GL_LIGHT_MODEL_AMBIENT, ga);
  for (std::size_t i = 0; i < s.lights.size(); ++i) {
    const GLenum L = GLenum(GL_LIGHT0 + i);
    const Light& l = s.lights[i];
    glEnable(L);
    // GL transforms the position and spot direction by the modelview current at glLightfv.
    const glm::dmat4 frame = l.frame == LightFrame::camera  ? glm::dmat4(1)
                             : l.frame == LightFrame::world ? view
                                                            : view * model;
    glLoadMatrixd(glm::value_ptr(frame));
    const GLfloat pos[4] = {float(l.position.x), float(l.position.y), float(l.position.z),
                            float(l.position.w)};
    glLightfv(L, GL_POSITION, pos);
    const GLfloat a[4] = {float(l.ambient.r), float(l.ambient.g), float(l.ambient.b), 1};
    const GLfloat d[4] = {float(l.diffuse.r), float(l.diffuse.g), float(l.diffuse.b), 1};
    const GLfloat sp[4] = {float(l.specular.r), float(l.specular.g), float(l.specular.b), 1};
    glLightfv(L, GL_AMBIENT, a);
    glLightfv(L, GL_DIFFUSE, d);
    glLightfv(L, GL_SPECULAR, sp);
    glLightf(L, GL_CONSTANT_ATTENUATION, float(l.attenuation.x));
    glLightf(L, GL_LINEAR_ATTENUATION, float(l.attenuation.y));
    glLightf(L, GL_QUADRATIC_ATTENUATION, float(l.attenuation.z));
    if (l.spot) {
      const GLfloat dir[3] = {float(l.spot->direction.x), float(l.spot->direction.y),
                              float(l.spot->direction.z)};
      glLightfv(L, GL_SPOT_DIRECTION, dir);
      glLightf(L, GL_SPOT_CUTOFF, float(l.spot->cutoff_degrees));
      glLightf(L, GL_SPOT_EXPONENT, float(l.spot->exponent));
    }
  }
  const Material m = resolve(Material{}, s.material);
  gl_colour(GL_FRONT_AND_BACK, GL_AMBIENT, m.ambient);
  gl_colour(GL_FRONT_AND_BACK, GL_DIFFUSE, m.diffuse);
  gl_colour(GL_FRONT_AND_BACK, GL_SPECULAR, m.specular);
  gl_colour(GL_FRONT_AND_BACK, GL_EMISSION, m.emissive);
  glMaterialf(GL_FRONT_AND_BACK, GL_SHININESS, float(m.shininess));
  glEnable(GL_NORMALIZE);
  glShadeModel(GL_SMOOTH);
  const glm::dmat4 mv = view * model;
  glLoadMatrixd(glm::value_ptr(mv));
  const std::vector<contract::V3> normals = contract::uniform_normals(points, faces);
  glBegin(GL_TRIANGLES);
  for (const std::vector<int>& f : faces)
    for (std::size_t c = 1; c + 1 < f.size(); ++c)
      for (int v : {f[0], f[c], f[c + 1]}) {
        glNormal3dv(&normals[std::size_t(v)].x);
        glVertex3dv(&points[std::size_t(v)].x);
      }
  glEnd();
  glFinish();
  std::vector<unsigned char> rgb(std::size_t(3 * s.width * s.height));
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, s.width, s.height, GL_RGB, GL_UNSIGNED_BYTE, rgb.data());
  return rgb;
}

struct FixedCase {
  const char* name;
  const char* json;
};

const FixedCase kCases[] = {
    {"headlightPlastic",
     R"({"material": {"diffuse": [0.8, 0.3, 0.2, 1], "specular": [0.7, 0.7, 0.7, 1], "shininess": 30}})"},
    {"pointAttenuatedAndDirectional",
     R"({"transform": [{"rotate": [30, 1, 1, 0]}], "global_ambient": [0.1, 0.15, 0.2, 1],
        "lights": [{"position": [1.5, 1, 2.5, 1], "attenuation": [0.5, 0.2, 0.1], "ambient": [0.1, 0, 0, 1]},
                   {"position": [-1, 0.5, 0.5, 0], "diffuse": [0.2, 0.4, 1, 1], "specular": [0.5, 0.5, 0.5, 1]}],
        "material": {"ambient": [0.3, 0.3, 0.3, 1], "diffuse": [0.7, 0.7, 0.5, 1], "specular": [0.9, 0.9, 0.9, 1],
                     "emissive": [0.05, 0, 0.05, 1], "shininess": 60}})"},
    {"spotBelowNinety",
     R"({"lights": [{"position": [0.5, 0.5, 3, 1], "spot": {"direction": [-0.15, -0.15, -1], "cutoff": 25, "exponent": 4}},
                   {"position": [0, 0, 1, 0], "frame": "camera", "diffuse": [0.1, 0.1, 0.1, 1]}],
        "material": {"specular": [0.5, 0.5, 0.5, 1], "shininess": 12}})"},
    {"objectFrameLightNonUniformScale",
     R"({"transform": [{"scale": [1.5, 0.8, 1]}, {"rotate": [40, 0, 1, 0]}],
        "lights": [{"position": [2, 1, 1, 1], "frame": "object"}], "material": {"specular": [0.4, 0.4, 0.4, 1], "shininess": 20}})"},
    // A view and a model that do not commute (both rotate): V·M and M·V put the light apart.
    {"objectFrameLightObliqueCamera",
     R"({"camera": {"position": [3, 2.5, 4.5], "focal_point": [0, 0, 0], "view_up": [0, 1, 0]},
        "transform": [{"rotate": [70, 0, 1, 0.3]}, {"scale": [1.3, 1, 0.8]}],
        "lights": [{"position": [1.8, 0.4, 0.6, 1], "frame": "object"},
                   {"position": [0, 1, 0, 0], "frame": "object", "diffuse": [0.3, 0.3, 0.6, 1],
                    "spot": {"direction": [0, -1, 0], "cutoff": 60, "exponent": 2}}],
        "material": {"specular": [0.5, 0.5, 0.5, 1], "shininess": 25}})"},
    {"worldAndCameraLightsObliqueCamera",
     R"({"camera": {"position": [-2, 3, 4], "focal_point": [0.2, 0, 0], "view_up": [0.3, 1, 0]},
        "transform": [{"rotate": [-40, 1, 0, 0]}],
        "lights": [{"position": [2, 2, 1, 0], "frame": "world"},
                   {"position": [-0.5, 0.5, 0, 1], "frame": "camera", "diffuse": [0.2, 0.5, 0.2, 1],
                    "spot": {"direction": [0.2, -0.2, -1], "cutoff": 35, "exponent": 3}}],
        "material": {"specular": [0.6, 0.6, 0.6, 1], "shininess": 40}})"},
};

class FixedFunction : public ::testing::TestWithParam<FixedCase> {};

}  // namespace

TEST_P(FixedFunction, gouraudBlinnMatchesMesasOwnLighting) {
  ExactSurface e = make_surface({Surface::sphere, 4, false, 1});
  const LoadedMesh sphere = as_loaded(std::move(e.mesh), "sphere");
  Scene s = parse_scene(GetParam().json, GetParam().name);
  s.width = 200;
  s.height = 150;
  s.shading = Shading::gouraud;
  s.specular = Highlight::blinn;
  const std::vector<unsigned char> a = test::render_offscreen(sphere, s).rgb,
                                   b = fixed_function(sphere, s);
  const test::Difference d = test::interior_difference(a, b, s.width, s.height);
  const std::size_t n = d.channels;
  const double mean = d.mean;
  const int worst = d.worst;
  const std::vector<unsigned char>& diff = d.image;
  ASSERT_GT(n, 5000u) << "the sphere is not in view";
  if (mean > 1.0 || worst > 3) {
    const std::string dir = ::testing::TempDir() + GetParam().name;
    test::write_rgb_png(dir + "-meshlit.png", a, s.width, s.height);
    test::write_rgb_png(dir + "-fixed-function.png", b, s.width, s.height);
    test::write_rgb_png(dir + "-diff.png", diff, s.width, s.height);
    ADD_FAILURE() << GetParam().name << ": mean " << mean << ", largest " << worst
                  << " (8-bit units); images " << dir << "-{meshlit,fixed-function,diff}.png";
  }
}

INSTANTIATE_TEST_SUITE_P(Cases, FixedFunction, ::testing::ValuesIn(kCases),
                         [](const ::testing::TestParamInfo<FixedCase>& i) {
                           return std::string(i.param.name);
                         });
