#include "lighting/vtk_scene.hpp"

#include <algorithm>
#include <cassert>
#include <chrono>
#include <optional>
#include <set>
#include <stdexcept>
#include <cmath>
#include <cstdio>

#include <vtkActor.h>
#include <vtkCallbackCommand.h>
#include <vtkCamera.h>
#include <vtkCell.h>
#include <vtkCellData.h>
#include <vtkCellArray.h>
#include <vtkCellPicker.h>
#include <vtkCullerCollection.h>
#include <vtkDoubleArray.h>
#include <vtkFloatArray.h>
#include <vtkTypeInt32Array.h>
#include <vtkLight.h>
#include <vtkMatrix4x4.h>
#include <vtkNew.h>
#include <vtkOpenGLPolyDataMapper.h>
#include <vtkOpenGLRenderWindow.h>
#include <vtkOpenGLState.h>
#include <vtkOpenGLShaderProperty.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkProperty.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkShader.h>
#include <vtkShaderProgram.h>
#include <vtkUnsignedCharArray.h>
#include <vtk_glew.h>
#include <glm/common.hpp>
#include <glm/geometric.hpp>
#include <glm/matrix.hpp>

#include "lighting/camera.hpp"
#include "lighting/face_values_mapper.hpp"
#include "lighting/fold.hpp"
#include "lighting/model.hpp"
#include "meshio/errors.hpp"
#include "meshio/normals.hpp"

namespace meshlit {

namespace {

// What the camera depends on: set_scene resolves it again only when one of these changed.
struct CameraInputs {
  Camera camera;
  glm::dmat4 model;
  int width, height;
  unsigned mesh_generation;
  bool operator==(const CameraInputs& o) const {
    const Camera &a = camera, &b = o.camera;
    return a.position == b.position && a.focal_point == b.focal_point && a.view_up == b.view_up &&
           a.view_angle_degrees == b.view_angle_degrees && a.clipping_range == b.clipping_range &&
           a.view == b.view && a.azimuth_degrees == b.azimuth_degrees &&
           a.elevation_degrees == b.elevation_degrees && a.zoom == b.zoom && model == o.model &&
           width == o.width && height == o.height && mesh_generation == o.mesh_generation;
  }
};

}  // namespace

struct SceneView::Impl {
  vtkNew<vtkRenderer> renderer;
  vtkNew<vtkActor> actor;
  vtkNew<FaceValuesMapper> mapper;
  vtkNew<vtkCallbackCommand> on_update;
  vtkNew<vtkPolyData> polydata;
  Scene scene;
  Material front, back;
  ShaderPlan plan;
  std::vector<ShaderReplacement> source;  // what the plan assembled, as VTK was given it
  bool have_plan = false;
  glm::dmat4 model{1};
  ViewStats stats;
  vtkShaderProgram* last_program = nullptr;
  std::set<vtkShaderProgram*> programs_seen;
  std::string vs, fs, gs;
  std::vector<std::string> uniforms;
  bool cpu = false;
  FlatLighting flat_lighting = FlatLighting::automatic;
  std::string mesh_path;
  unsigned mesh_generation = 0;  // counts set_mesh calls
  std::vector<std::uint32_t> face_first_triangle;  // per mesh face, and one past the last
  // The box around every vertex of the mesh, isolated ones included: what the camera frames,
  // whichever vertices the shading draws (flat and the file's normals draw face corners only).
  std::optional<Bounds> mesh_box;
  // Vertices no face uses, where the polydata holds face corners only: with the polydata's
  // points they are every vertex, for the 1e18 test.
  std::vector<Vec3d> unreferenced;
  // The last exact 1e18 test: the model matrix and mesh it was for, and its result. The app
  // calls set_scene at every edit; the vertices are gone through again only when these change.
  struct Reach {
    glm::dmat4 model;
    unsigned mesh_generation;
    double value;
  };
  std::optional<Reach> reach;
  std::optional<CameraInputs> camera_inputs;
  // The drawn triangles' smallest normal clearance (fold.hpp), with the `mesh_generation` it
  // was found for: found the first time a Phong plan needs it.
  std::optional<std::pair<unsigned, double>> normal_clearance;

  double clearance();  // normal_clearance's value for the current mesh

  void upload(vtkShaderProgram* p);
  void cpu_colours();
};

namespace {

float f(double x) {
  return float(x);
}

void set3(vtkShaderProgram* p, const char* name, const std::vector<glm::dvec3>& v) {
  std::vector<float> a;
  for (const glm::dvec3& x : v) a.insert(a.end(), {f(x.x), f(x.y), f(x.z)});
  if (!v.empty())
    p->SetUniform3fv(name, int(v.size()), reinterpret_cast<const float(*)[3]>(a.data()));
}
void set4(vtkShaderProgram* p, const char* name, const std::vector<glm::dvec4>& v) {
  std::vector<float> a;
  for (const glm::dvec4& x : v) a.insert(a.end(), {f(x.x), f(x.y), f(x.z), f(x.w)});
  if (!v.empty())
    p->SetUniform4fv(name, int(v.size()), reinterpret_cast<const float(*)[4]>(a.data()));
}
void set1(vtkShaderProgram* p, const char* name, const std::vector<double>& v) {
  std::vector<float> a(v.begin(), v.end());
  if (!v.empty()) p->SetUniform1fv(name, int(v.size()), a.data());
}
// Beyond float's range a colour product would be inf on the GPU (and 0 * inf = NaN); any
// product this large saturates wherever it is not attenuated away (docs/scene-format.md).
constexpr double kMaxProduct = 1e30;
glm::dvec3 product(const Rgba& a, const Rgba& b, double scale) {
  const glm::dvec3 p = glm::dvec3(a) * glm::dvec3(b) / scale;
  return glm::min(p, glm::dvec3(kMaxProduct));
}
// A side's colour products, formed in double: a_m·A_global, and per light a_m·a_i, d_m·d_i,
// s_m·s_i divided by the light's attenuation scale (its coefficients are divided by the same).
void set_material(vtkShaderProgram* p, const std::string& side, const Material& m,
                  const Rgba& global_ambient, const std::vector<EyeLight>& lights,
                  const std::vector<double>& scale) {
  const float e[3] = {f(m.emissive.r), f(m.emissive.g), f(m.emissive.b)};
  // Setting a uniform the compiler dropped is harmless: VTK looks it up and skips it.
  const glm::dvec3 ga = product(m.ambient, global_ambient, 1);
  const float g[3] = {f(ga.x), f(ga.y), f(ga.z)};
  p->SetUniform3f(("meshlit" + side + "GlobalAmbient").c_str(), g);
  std::vector<glm::dvec3> ambient, diffuse, specular;
  for (std::size_t i = 0; i < lights.size(); ++i) {
    ambient.push_back(product(m.ambient, lights[i].ambient, scale[i]));
    diffuse.push_back(product(m.diffuse, lights[i].diffuse, scale[i]));
    specular.push_back(product(m.specular, lights[i].specular, scale[i]));
  }
  set3(p, ("meshlit" + side + "LightAmbient").c_str(), ambient);
  set3(p, ("meshlit" + side + "LightDiffuse").c_str(), diffuse);
  set3(p, ("meshlit" + side + "LightSpecular").c_str(), specular);
  p->SetUniform3f(("meshlit" + side + "Emissive").c_str(), e);
  // Past float's range the shader's pow() would make 0 * inf = NaN where n.h = 1; any exponent
  // this large gives the same image (x^s is 0 for x < 1, 1 for x = 1).
  p->SetUniformf(("meshlit" + side + "Shininess").c_str(), f(std::min(m.shininess, 1e30)));
  p->SetUniformf(("meshlit" + side + "Alpha").c_str(), f(m.diffuse.a));
}

}  // namespace

void SceneView::Impl::upload(vtkShaderProgram* p) {
  stats.program_failed = stats.program_failed || mapper->build_failed();
  if (p != last_program) {
    // A program VTK (re)built: keep its source as compiled, and what stayed active.
    last_program = p;
    // VTK's shader cache hands back a program it compiled before when a plan returns (a
    // batch's items alternating two plans): that is a reuse, not a build.
    if (programs_seen.insert(p).second) ++stats.program_builds;
    vs = p->GetVertexShader() ? p->GetVertexShader()->GetSource() : "";
    fs = p->GetFragmentShader() ? p->GetFragmentShader()->GetSource() : "";
    gs = p->GetGeometryShader() ? p->GetGeometryShader()->GetSource() : "";
    uniforms.clear();
    GLint count = 0;
    glGetProgramiv(GLuint(p->GetHandle()), GL_ACTIVE_UNIFORMS, &count);
    for (GLint i = 0; i < count; ++i) {
      char name[256];
      GLsizei len = 0;
      GLint size = 0;
      GLenum type = 0;
      glGetActiveUniform(GLuint(p->GetHandle()), GLuint(i), sizeof name, &len, &size, &type, name);
      std::string s(name, std::size_t(len));
      if (const std::size_t b = s.find('['); b != std::string::npos) s.resize(b);
      uniforms.push_back(s);
    }
  }
  vtkCamera* cam = renderer->GetActiveCamera();
  glm::dvec3 pos, focal, up;
  cam->GetPosition(&pos.x);
  cam->GetFocalPoint(&focal.x);
  cam->GetViewUp(&up.x);
  const glm::dmat4 view = view_matrix(pos, focal, up);
  std::vector<EyeLight> lights = eye_lights(scene.lights, view, model);
  // The largest eye coordinate of the mesh's box corners, the scene's reach: how far apart
  // float can place a lit point and the eye, or a point light the mesh reaches, is a few ulps
  // of it. The shader takes P within that of a point light, or of the eye, as at it
  // (point_light_vector.glsl).
  double reach = 0;
  auto reach_to = [&reach](const glm::dvec3& q) {
    reach = std::max({reach, std::abs(q.x), std::abs(q.y), std::abs(q.z)});
  };
  {
    double b[6];
    polydata->GetBounds(b);
    const glm::dmat4 mv = view * model;
    if (b[0] <= b[1])
      for (int corner = 0; corner < 8; ++corner)
        reach_to(glm::dvec3(mv * glm::dvec4(b[corner & 1], b[2 + ((corner >> 1) & 1)],
                                             b[4 + ((corner >> 2) & 1)], 1)));
  }
  // A point light past 1e8 times the mesh's reach: over the whole mesh its direction and
  // distance are the same to float's precision (the mesh spans 1e-8 of its distance), and
  // float could not hold its distance's square (1e20 squared) or its position (past 3e38).
  // It goes to the GPU as that direction at kFarLight, its fall-off taken once here in double
  // and folded into its colours.
  std::vector<double> far_falloff(lights.size(), 1.0);
  for (std::size_t i = 0; i < lights.size(); ++i) {
    EyeLight& l = lights[i];
    if (l.at_infinity) continue;
    const double k = std::max({std::abs(l.position.x), std::abs(l.position.y), std::abs(l.position.z)});
    if (k > 1e8 * reach) {
      const glm::dvec3 u = l.position / k;
      const double d = k * glm::length(u);  // may be inf (a zero coefficient then adds 0, not NaN)
      const glm::dvec3& a = l.attenuation;
      const double den = a.x + (a.y > 0 ? a.y * d : 0) + (a.z > 0 ? a.z * d * d : 0);
      far_falloff[i] = std::isfinite(den) ? 1 / std::max(den, 1e-20) : 0;
      l.attenuation = glm::dvec3(1, 0, 0);
      l.position = u * kFarLight;
    }
  }
  p->SetUniformf("meshlitAtPoint", f(reach * kAtPointFloat));
  std::vector<glm::dvec3> position, spot_dir;
  std::vector<glm::dvec4> attenuation;
  std::vector<double> spot_cos, spot_exp, scale;
  for (std::size_t i = 0; i < lights.size(); ++i) {
    const EyeLight& l = lights[i];
    position.push_back(l.at_infinity ? l.direction : l.position);
    // 1/(a + b·d + c·d²) times the colours is the same with all of them, and the 1e-20 floor,
    // divided by s. s is 1 unless a coefficient is past 1e30, so that the GPU works with the
    // contract's own numbers wherever float holds them; beyond, s brings the largest to 1e30
    // (attenuation [1e35, 0, 0] with a light of 1e34 gives 0.1) and the floor with it, kept
    // above float's smallest normal.
    const glm::dvec3& k = l.attenuation;
    const double largest = std::max({k.x, k.y, k.z});
    scale.push_back(l.at_infinity || largest <= 1e30 ? 1.0 : largest / 1e30);
    attenuation.push_back(glm::dvec4(k / scale.back(), std::max(1e-20 / scale.back(), 1e-37)));
    spot_dir.push_back(l.spot_direction);
    // A light without a spot, in a shader that evaluates every spot anyway: always inside.
    // The edge's allowance for float's rounding of c (model.hpp, kSpotEdgeFloat).
    spot_cos.push_back(!l.spot ? -2.0 : spot_edge_cos(l.spot_cos_cutoff, kSpotEdgeFloat));
    // Past float's range c^exponent would be pow(c, inf); as with shininess, any exponent this
    // large gives the same image (0 for c < 1, 1 for c = 1).
    spot_exp.push_back(l.spot ? std::min(l.spot_exponent, 1e30) : 0.0);
  }
  set3(p, "meshlitLightPosition", position);
  set4(p, "meshlitLightAttenuation", attenuation);
  set3(p, "meshlitSpotDirection", spot_dir);
  set1(p, "meshlitSpotCosCutoff", spot_cos);
  set1(p, "meshlitSpotExponent", spot_exp);
  // The colours go divided by the scale, and a far light's times its fall-off (above; a
  // fall-off of 0 leaves them 0).
  std::vector<double> colour_scale = scale;
  for (std::size_t i = 0; i < lights.size(); ++i)
    if (far_falloff[i] != 1.0)
      colour_scale[i] = far_falloff[i] > 0 ? scale[i] / far_falloff[i] : HUGE_VAL;
  set_material(p, "Front", front, scene.global_ambient, lights, colour_scale);
  set_material(p, "Back", back, scene.global_ambient, lights, colour_scale);
  p->SetUniformi("meshlitMirrored", glm::determinant(glm::dmat3(model)) < 0 ? 1 : 0);
  const glm::dmat3 linear(view * model);
  float mv[9];
  for (int c = 0; c < 3; ++c)
    for (int r = 0; r < 3; ++r) mv[3 * c + r] = f(linear[c][r]);  // column-major, as GL takes it
  p->SetUniformMatrix3x3("meshlitModelViewLinear", mv);
  // Flat shading's face normals come from a texture buffer, not through VTK's normal matrix.
  // Scaled into float's range where it is not (normal_matrix_scale): the shaders normalize it.
  const glm::dmat3 nm = normal_matrix(view * model);
  const double k = normal_matrix_scale(normal_matrix(model));
  for (int c = 0; c < 3; ++c)
    for (int r = 0; r < 3; ++r) mv[3 * c + r] = f(nm[c][r] * k);
  p->SetUniformMatrix3x3("meshlitNormalMatrix", mv);
}

double SceneView::Impl::clearance() {
  if (!normal_clearance || normal_clearance->first != mesh_generation) {
    double c = -1;  // no normals to draw with: take the fallback
    auto* normals = vtkFloatArray::SafeDownCast(polydata->GetPointData()->GetNormals());
    auto* corners = vtkTypeInt32Array::SafeDownCast(polydata->GetPolys()->GetConnectivityArray());
    if (normals && corners && normals->GetNumberOfComponents() == 3)
      c = min_normal_clearance(normals->GetPointer(0), std::size_t(normals->GetNumberOfTuples()),
                               corners->GetPointer(0),
                               std::size_t(corners->GetNumberOfValues() / 3));
    normal_clearance = {mesh_generation, c};
  }
  return normal_clearance->second;
}

void SceneView::Impl::cpu_colours() {
  vtkCamera* cam = renderer->GetActiveCamera();
  glm::dvec3 pos, focal, up;
  cam->GetPosition(&pos.x);
  cam->GetFocalPoint(&focal.x);
  cam->GetViewUp(&up.x);
  const glm::dmat4 view = view_matrix(pos, focal, up), mv = view * model;
  const glm::dmat3 nm = normal_matrix(mv);
  const std::vector<EyeLight> lights = eye_lights(scene.lights, view, model);
  vtkPoints* points = polydata->GetPoints();
  vtkDataArray* normals = polydata->GetPointData()->GetNormals();
  // Flat shading's vertices carry no normal; its callers ask for Gouraud (shot_item.cpp).
  if (!normals) throw std::logic_error("CPU lighting is per vertex: Gouraud shading only");
  vtkNew<vtkUnsignedCharArray> colours;
  colours->SetName("meshlitColours");
  colours->SetNumberOfComponents(4);
  colours->SetNumberOfTuples(points->GetNumberOfPoints());
  for (vtkIdType i = 0; i < points->GetNumberOfPoints(); ++i) {
    glm::dvec3 p, n;
    points->GetPoint(i, &p.x);
    normals->GetTuple(i, &n.x);
    const glm::dvec3 pe = glm::dvec3(mv * glm::dvec4(p, 1));
    const Shade sh =
        shade(pe, safe_normalize(nm * n), front, scene.global_ambient, lights, scene.specular);
    for (int k = 0; k < 4; ++k) colours->SetComponent(i, k, std::lround(sh.colour[k] * 255));
  }
  polydata->GetPointData()->SetScalars(colours);
}

SceneView::SceneView() : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.actor->SetMapper(m.mapper);
  m.mapper->SetInputData(m.polydata);
  m.mapper->ScalarVisibilityOff();
  m.renderer->AddActor(m.actor);
  // One headlight keeps VTK's light complexity above 0, without which its templates drop the
  // eye-space normal and position; its values are never used.
  m.renderer->AutomaticLightCreationOff();
  vtkNew<vtkLight> keep;
  keep->SetLightTypeToHeadlight();
  m.renderer->AddLight(keep);
  // No culling: VTK's frustum culler skips an actor outside the view before its mapper runs,
  // so no shader program is built and meshlit-shot took the valid scene for a failed build.
  // The GPU clips what is out of view anyway, and the image is then the background.
  m.renderer->GetCullers()->RemoveAllItems();
  m.on_update->SetClientData(&m);
  m.on_update->SetCallback([](vtkObject*, unsigned long, void* self, void* program) {
    static_cast<Impl*>(self)->upload(static_cast<vtkShaderProgram*>(program));
  });
  m.mapper->AddObserver(vtkCommand::UpdateShaderEvent, m.on_update);
}

SceneView::~SceneView() = default;

vtkRenderer* SceneView::renderer() {
  return impl_->renderer;
}

void SceneView::set_mesh(const LoadedMesh& lm, const Scene& scene) {
  const auto t0 = std::chrono::steady_clock::now();
  const bool creases = scene.normals.crease_angle_degrees < 180;
  // Normals follow the file's vertices. The reader's record serves as the table as it is;
  // creases need adjacency, and a mesh without a record needs the walk: those are built.
  FaceTable built;
  FaceTableView table;
  if (creases || !recorded_face_table(lm, table)) {
    built = face_table(lm, creases);
    table = built;
  }
  NormalOptions o;
  o.face = scene.normals.face == FaceNormalSource::newell ? FaceNormalMethod::newell
                                                          : FaceNormalMethod::cross;
  switch (scene.normals.vertex) {
    case VertexNormalSource::uniform:
      o.weighting = VertexWeighting::uniform;
      break;
    case VertexNormalSource::area:
      o.weighting = VertexWeighting::area;
      break;
    case VertexNormalSource::angle:
      o.weighting = VertexWeighting::angle;
      break;
    case VertexNormalSource::max:
      o.weighting = VertexWeighting::max;
      break;
    case VertexNormalSource::file:
      break;
  }
  o.crease_angle_degrees = scene.normals.crease_angle_degrees;
  // The second core halves the face loop on big meshes; below about 100k faces starting a
  // thread costs more than it saves. The split is by face index, so a mesh's normals depend
  // on its size only, never on the machine or on timing.
  o.threads = table.face_count() >= 100000 ? 2 : 1;
  o.face_normals = false;  // Gouraud and Phong draw the vertex normals only
  const bool from_file = scene.normals.vertex == VertexNormalSource::file;
  if (from_file && lm.file_corner_normals.empty())
    throw InputError(
        lm.path, "",
        std::string("the scene asks for the file's vertex normals (normals.vertex \"file\") and ") +
            (lm.file_normals_unusable.empty() ? "it has none" : lm.file_normals_unusable));

  // Render vertices: one per normal slot; one per face corner where every corner has a normal
  // of its own (the file's own normals); flat shading needs none, its per-face values go to a
  // texture buffer, one entry per drawn triangle, and its vertices stay shared.
  const bool flat = scene.shading == Shading::flat;
  const bool per_corner = from_file && !flat;
  Normals<double> n;
  if (flat || from_file)  // the file's normals fall back on the face's where they have none
    compute_face_normals<double>(table, o.face, n.face);
  if (!flat && !from_file)
    compute_normals(table, o, n);
  impl_->stats.normals_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();

  // VTK's arrays are filled through their raw pointers and the triangles handed over whole
  // (offsets and connectivity), not point by point and cell by cell: at 1M faces that was
  // most of the 70 ms between the normals and the first frame. Points stay double: VTK shifts
  // and scales them before it drops to single precision, which keeps a mesh far from the
  // origin steady.
  vtkNew<vtkDoubleArray> xyz;
  xyz->SetNumberOfComponents(3);
  vtkNew<vtkFloatArray> normals;
  normals->SetNumberOfComponents(3);
  normals->SetName("Normals");
  const std::size_t nc = table.corner_vertex.size();
  vtkNew<vtkFloatArray> face_values;  // flat
  if (flat) {
    const std::size_t nv = table.points.size();
    xyz->SetNumberOfTuples(vtkIdType(nv));
    double* pp = xyz->GetPointer(0);
    for (std::size_t v = 0; v < nv; ++v)
      for (int k = 0; k < 3; ++k) pp[3 * v + k] = table.points[v][k];
    // The values are two texels a triangle: past the GL's texture-buffer size they would be
    // cut short and the faces beyond drawn with whatever the fetch returns.
    std::size_t triangles = 0;
    for (std::size_t face = 0; face < table.face_count(); ++face)
      triangles += table.face_start[face + 1] - table.face_start[face] - 2;
    int max_texels = 0;  // asked through VTK's GL state: this library links no GL of its own
    if (auto* w = vtkOpenGLRenderWindow::SafeDownCast(impl_->renderer->GetRenderWindow()))
      if (w->GetState()) w->GetState()->vtkglGetIntegerv(GL_MAX_TEXTURE_BUFFER_SIZE, &max_texels);
    if (triangles > flat_triangle_limit(max_texels))
      throw InputError(lm.path, "",
                       "has " + std::to_string(triangles) + " triangles, more than the " +
                           std::to_string(flat_triangle_limit(max_texels)) +
                           " that flat shading can hold here (use gouraud or phong)");
    fill_face_values(table, n.face, face_values);
  } else if (per_corner) {
    xyz->SetNumberOfTuples(vtkIdType(nc));
    normals->SetNumberOfTuples(vtkIdType(nc));
    double* pp = xyz->GetPointer(0);
    float* np = normals->GetPointer(0);
    for (std::size_t face = 0; face < table.face_count(); ++face)
      for (std::size_t c = table.face_start[face]; c < table.face_start[face + 1]; ++c) {
        const Vec3d& p = table.points[table.corner_vertex[c]];
        // Made unit here, in double, by the largest component first: a stored [1e300, 0, 0]
        // would be inf in float. A zero normal has no direction, and the corner takes its
        // face's normal, as Phong's vanishing blend does (the contract's n is unit), so that
        // Gouraud and Phong agree on it.
        Vec3d fn = lm.file_corner_normals[c];
        const double big = std::max({std::abs(fn[0]), std::abs(fn[1]), std::abs(fn[2])});
        if (big > 0) {
          fn /= big;
          fn /= fn.norm();
        } else {
          fn = n.face[face];
        }
        for (int k = 0; k < 3; ++k) {
          pp[3 * c + k] = p[k];
          np[3 * c + k] = float(fn[k]);
        }
      }
  } else {
    const std::size_t slots = n.vertex.size();
    xyz->SetNumberOfTuples(vtkIdType(slots));
    normals->SetNumberOfTuples(vtkIdType(slots));
    double* pp = xyz->GetPointer(0);
    float* np = normals->GetPointer(0);
    for (std::size_t s = 0; s < slots; ++s) {
      const std::size_t v = n.slot_vertex.empty() ? s : n.slot_vertex[s];
      for (int k = 0; k < 3; ++k) {
        pp[3 * s + k] = table.points[v][k];
        np[3 * s + k] = float(n.vertex[s][k]);
      }
    }
  }
  vtkNew<vtkPoints> points;
  points->SetData(xyz);
  // Kept aside until nothing below can throw: a mesh refused here leaves the view as it was.
  std::optional<Bounds> mesh_box;
  if (!table.points.empty()) {
    Bounds box{glm::dvec3(HUGE_VAL), glm::dvec3(-HUGE_VAL)};
    for (const Vec3d& p : table.points) {
      box.lo = glm::min(box.lo, glm::dvec3(p[0], p[1], p[2]));
      box.hi = glm::max(box.hi, glm::dvec3(p[0], p[1], p[2]));
    }
    mesh_box = box;
  }
  std::vector<Vec3d> unreferenced;
  if (per_corner) {
    std::vector<char> used(table.vertex_count(), 0);
    for (const std::uint32_t v : table.corner_vertex) used[v] = 1;
    for (std::size_t v = 0; v < used.size(); ++v)
      if (!used[v]) unreferenced.push_back(table.points[v]);
  }
  // Polygons as fans from their first vertex, as the contract has every renderer split them.
  std::vector<std::uint32_t>& first = impl_->face_first_triangle;
  first.assign(1, 0);
  first.reserve(table.face_count() + 1);
  std::size_t triangles = 0;
  for (std::size_t face = 0; face < table.face_count(); ++face) {
    triangles += table.face_start[face + 1] - table.face_start[face] - 2;
    first.push_back(std::uint32_t(triangles));
  }
  // 32-bit indices: half the memory of vtkIdType's 64 bits, 16 MB at 1M faces. A mesh of
  // more corners than that can index is refused (no reader's limit rules it out for long
  // polygons of small indices).
  if (3 * triangles >= std::size_t(INT32_MAX))
    throw InputError(lm.path, "", "has " + std::to_string(triangles) +
                                      " triangles to draw, more than the 715827882 meshlit can");
  vtkNew<vtkTypeInt32Array> cell_offsets, connectivity;
  cell_offsets->SetNumberOfValues(vtkIdType(triangles + 1));
  connectivity->SetNumberOfValues(vtkIdType(3 * triangles));
  std::int32_t* off = cell_offsets->GetPointer(0);
  std::int32_t* con = connectivity->GetPointer(0);
  std::size_t t = 0;
  for (std::size_t face = 0; face < table.face_count(); ++face) {
    const std::uint32_t b = table.face_start[face], e = table.face_start[face + 1];
    for (std::uint32_t c = b + 1; c + 1 < e; ++c, ++t) {
      off[t] = std::int32_t(3 * t);
      // The vertex drawn at corner k: flat draws the file's vertices themselves, the file's
      // corner normals a vertex a corner, and the others a vertex a normal slot. Asked per
      // corner rather than tabled: a table was 24 MB at 1M faces, all of it page faults.
      auto vertex = [&](std::uint32_t k) {
        return std::int32_t(flat         ? table.corner_vertex[k]
                            : per_corner ? k
                                         : n.slot_of_corner(table, k));
      };
      con[3 * t] = vertex(b);
      con[3 * t + 1] = vertex(c);
      con[3 * t + 2] = vertex(c + 1);
    }
  }
  off[triangles] = std::int32_t(3 * triangles);
  vtkNew<vtkCellArray> tris;
  tris->SetData(cell_offsets, connectivity);
  impl_->mesh_path = lm.path;
  ++impl_->mesh_generation;
  impl_->stats.program_failed = false;
  impl_->mesh_box = mesh_box;
  impl_->unreferenced = std::move(unreferenced);
  impl_->reach.reset();
  impl_->polydata->SetPoints(points);
  // Only the arrays this mode draws with: the last mesh's are dropped.
  impl_->polydata->GetPointData()->Initialize();
  impl_->polydata->GetCellData()->Initialize();
  if (flat)
    impl_->polydata->GetCellData()->AddArray(face_values);
  else
    impl_->polydata->GetPointData()->SetNormals(normals);
  impl_->polydata->SetPolys(tris);
  impl_->polydata->Modified();
}

void SceneView::set_scene(const Scene& s, const Material& front, const Material& back,
                          bool specialize) {
  Impl& m = *impl_;
  m.scene = s;
  m.front = front;
  m.back = back;
  m.model = model_matrix(s.transform);
  vtkNew<vtkMatrix4x4> um;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) um->SetElement(r, c, m.model[c][r]);  // glm is column-major
  m.actor->SetUserMatrix(um);
  // Rendering works in single precision: refuse what float cannot place, by the contract's
  // rule, on the transformed vertices. The transformed box bounds them: only when the box
  // reaches past 1e18 are the vertices themselves taken through M.
  Bounds box;
  if (m.mesh_box) {
    box = *m.mesh_box;
  } else {
    double b[6];
    m.polydata->GetBounds(b);
    box = Bounds{{b[0], b[2], b[4]}, {b[1], b[3], b[5]}};
  }
  const Bounds world = transformed_bounds(box, m.model);
  auto max_abs = [](const glm::dvec3& p) {
    return std::max({std::abs(p.x), std::abs(p.y), std::abs(p.z)});
  };
  double reach = std::max(max_abs(world.lo), max_abs(world.hi));
  if (!(reach <= 1e18) && m.reach && m.reach->model == m.model &&
      m.reach->mesh_generation == m.mesh_generation) {
    reach = m.reach->value;
  } else if (!(reach <= 1e18)) {
    reach = 0;
    auto take = [&](const double* q) {
      const glm::dvec3 p(m.model * glm::dvec4(q[0], q[1], q[2], 1));
      reach = std::max(reach, max_abs(p));
      if (!std::isfinite(p.x + p.y + p.z)) reach = HUGE_VAL;
    };
    if (vtkPoints* pts = m.polydata->GetPoints())
      for (vtkIdType i = 0; i < pts->GetNumberOfPoints(); ++i) take(pts->GetPoint(i));
    for (const Vec3d& p : m.unreferenced) take(p.data());
    m.reach = Impl::Reach{m.model, m.mesh_generation, reach};
  }
  if (!(reach <= 1e18)) {
    char amount[32] = "past double's range";  // %g: std::to_string's %f wrote 300 digits
    if (std::isfinite(reach)) std::snprintf(amount, sizeof amount, "%.6g", reach);
    throw InputError(m.mesh_path, "",
                     std::string("the transformed mesh reaches ") + amount +
                         ", beyond the 1e18 that single-precision rendering can place");
  }
  m.renderer->SetBackground(s.background.r, s.background.g, s.background.b);

  if (m.cpu) {
    // Drawn unlit with the vertex colours: no shader replacements at all.
    m.actor->GetShaderProperty()->ClearAllShaderReplacements();
    m.actor->GetShaderProperty()->SetGeometryShaderCode(nullptr);
    m.have_plan = false;
    m.actor->GetProperty()->LightingOff();
    m.mapper->ScalarVisibilityOn();
    m.mapper->SetColorModeToDirectScalars();
    m.mapper->SetScalarModeToUsePointData();
  } else {
    m.actor->GetProperty()->LightingOn();
    m.mapper->ScalarVisibilityOff();
    m.polydata->GetPointData()->SetScalars(nullptr);
  }
  vtkRenderWindow* rw = m.renderer->GetRenderWindow();
  int w = s.width, h = s.height;  // the image's size: the window's where it has one
  if (rw && rw->GetSize()[0] > 0) {
    w = rw->GetSize()[0];
    h = rw->GetSize()[1];
  }
  ShaderPlan plan = plan_shader(s, front, back, specialize);
  if (plan.shading == Shading::flat) {
    const std::size_t triangles = m.face_first_triangle.empty() ? 0 : m.face_first_triangle.back();
    plan.flat_per_fragment =
        m.flat_lighting == FlatLighting::per_fragment ||
        (m.flat_lighting == FlatLighting::automatic && flat_lit_per_fragment(triangles, w, h));
  }
  m.mapper->set_first_vertex_provokes(plan.shading == Shading::flat && plan.flat_per_fragment &&
                                      !m.cpu);
  // A mesh whose Phong normals cannot vanish gets no fold test (fold.hpp). Not specialized,
  // the shader keeps it, as it keeps every other feature; multisampled too, as a pixel's
  // fragment is shaded at its centre, inside the triangle or not.
  const bool multisampled = rw && rw->GetMultiSamples() > 1;
  if (plan.shading == Shading::phong && specialize && !m.cpu && !multisampled)
    plan.fold_fallback = interpolated_normal_may_vanish(m.clearance(), glm::dmat3(m.model));
  // The model's normal matrix beyond float's range (a mesh flattened by a scale of 1e-39):
  // meshlit's own, scaled, where VTK's would be inf. The camera turns, never scales, so the
  // model decides; one bit of margin either way is in normal_matrix_scale's 2^±100.
  if (plan.shading != Shading::flat && !m.cpu)
    plan.own_normal_matrix = normal_matrix_scale(normal_matrix(m.model)) != 1;
  std::vector<ShaderReplacement> source = shader_replacements(plan);
  auto same = [](const std::vector<ShaderReplacement>& a, const std::vector<ShaderReplacement>& b) {
    if (a.size() != b.size()) return false;
    for (std::size_t i = 0; i < a.size(); ++i)
      if (a[i].vertex != b[i].vertex || a[i].geometry != b[i].geometry || a[i].tag != b[i].tag ||
          a[i].code != b[i].code)
        return false;
    return true;
  };
  const bool structural = !m.have_plan || !same(source, m.source);
  if (structural) m.stats.program_failed = false;  // the next draws build anew
  if (structural && !m.cpu) {
    vtkShaderProperty* sp = m.actor->GetShaderProperty();
    sp->ClearAllShaderReplacements();
    sp->SetGeometryShaderCode(nullptr);
    for (const ShaderReplacement& r : source) {
      if (r.geometry)
        sp->SetGeometryShaderCode(r.code.c_str());
      else if (r.vertex)
        sp->AddVertexShaderReplacement(r.tag, true, r.code, false);
      else
        sp->AddFragmentShaderReplacement(r.tag, true, r.code, false);
    }
    m.plan = plan;
    m.source = std::move(source);
    m.have_plan = true;
  }
  const bool translucent = front.diffuse.a < 1 || (s.two_sided && back.diffuse.a < 1);
  m.actor->SetForceTranslucent(translucent);
  m.renderer->SetUseDepthPeeling(translucent);

  // The camera (camera.hpp), set again only when what it depends on changed: so that in the
  // app, editing a light keeps the camera the user turned.
  const CameraInputs inputs{s.camera, m.model, w, h, m.mesh_generation};
  if (!m.camera_inputs || !(*m.camera_inputs == inputs)) {
    const CameraPose pose = resolve_camera(s.camera, world, w, h, s.file);
    vtkCamera* cam = m.renderer->GetActiveCamera();
    cam->SetPosition(&pose.position.x);
    cam->SetFocalPoint(&pose.focal_point.x);
    cam->SetViewUp(&pose.view_up.x);
    cam->SetViewAngle(pose.view_angle_degrees);
    if (s.camera.clipping_range) {
      apply_clipping_range(m.renderer, (*s.camera.clipping_range)[0],
                           (*s.camera.clipping_range)[1]);
    } else {
      double wb[6] = {world.lo.x, world.hi.x, world.lo.y, world.hi.y, world.lo.z, world.hi.z};
      m.renderer->ResetCameraClippingRange(wb);
    }
    m.camera_inputs = inputs;
  }
  if (m.cpu) m.cpu_colours();
}

void SceneView::set_cpu_lighting(bool on) {
  impl_->cpu = on;
}

void SceneView::set_flat_lighting(FlatLighting where) {
  impl_->flat_lighting = where;
}

bool SceneView::uploads_vertex_colours() const {
  return impl_->polydata->GetPointData()->GetScalars() != nullptr;
}

const Scene& SceneView::scene() const {
  return impl_->scene;
}
const Material& SceneView::front() const {
  return impl_->front;
}
const Material& SceneView::back() const {
  return impl_->back;
}
glm::dmat4 SceneView::model() const {
  return impl_->model;
}
vtkActor* SceneView::actor() {
  return impl_->actor;
}
vtkPolyData* SceneView::const_actor_input() const {
  return impl_->polydata;
}
vtkMatrix4x4* SceneView::const_actor_matrix() const {
  return impl_->actor->GetUserMatrix();
}
std::size_t SceneView::face_of_triangle(long long cell) const {
  const std::vector<std::uint32_t>& first = impl_->face_first_triangle;
  if (first.size() < 2 || cell < 0) return first.empty() ? 0 : first.size() - 1;
  // The last face whose first triangle is at or before the cell.
  const auto it = std::upper_bound(first.begin(), first.end(), std::uint64_t(cell));
  return std::size_t(it - first.begin()) - 1;
}

const ShaderPlan& SceneView::plan() const {
  return impl_->plan;
}
ViewStats SceneView::stats() const {
  return impl_->stats;
}
std::string SceneView::vertex_source() const {
  return impl_->vs;
}
std::string SceneView::fragment_source() const {
  return impl_->fs;
}
std::string SceneView::geometry_source() const {
  return impl_->gs;
}
std::vector<std::string> SceneView::active_uniforms() const {
  return impl_->uniforms;
}

void apply_clipping_range(vtkRenderer* renderer, double near, double far) {
  vtkCamera* cam = renderer->GetActiveCamera();
  double b[6];
  renderer->ComputeVisiblePropBounds(b);
  if (b[0] <= b[1]) {
    glm::dvec3 pos, focal;
    cam->GetPosition(&pos.x);
    cam->GetFocalPoint(&focal.x);
    const glm::dvec3 dir = glm::normalize(focal - pos);
    double lo = HUGE_VAL, hi = -HUGE_VAL;
    for (int corner = 0; corner < 8; ++corner) {
      const glm::dvec3 c(b[corner & 1], b[2 + ((corner >> 1) & 1)], b[4 + ((corner >> 2) & 1)]);
      const double depth = glm::dot(c - pos, dir);
      lo = std::min(lo, depth);
      hi = std::max(hi, depth);
    }
    // A span of 0 (a flat mesh square to the view) still gets a margin, relative to its depth.
    const double pad = 0.01 * std::max(hi - lo, 1e-3 * std::max(std::abs(lo), std::abs(hi)));
    const double tight_near = std::max(near, lo - pad), tight_far = std::min(far, hi + pad);
    if (std::isfinite(pad) && tight_near < tight_far) {  // else all is clipped either way
      near = tight_near;
      far = tight_far;
    }
  }
  cam->SetClippingRange(near, far);
}

FrameTiming time_frames(vtkRenderWindow* window, vtkRenderer* renderer, int frames) {
  using Clock = std::chrono::steady_clock;
  auto since = [](Clock::time_point t) {
    return std::chrono::duration<double, std::milli>(Clock::now() - t).count();
  };
  FrameTiming t;
  auto t0 = Clock::now();
  window->Render();
  window->WaitForCompletion();
  t.first_ms = since(t0);
  if (frames <= 0) return t;
  t0 = Clock::now();
  for (int i = 0; i < frames; ++i) {
    renderer->GetActiveCamera()->Modified();
    window->Render();
    window->WaitForCompletion();
  }
  t.frame_ms = since(t0) / frames;
  return t;
}

}  // namespace meshlit
