#include "lighting/shader.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "lighting/glsl_snippets.hpp"  // generated from lighting/glsl/
#include "lighting/model.hpp"

namespace meshlit {

bool SidePlan::any_specular() const {
  for (const LightPlan& l : lights)
    if (l.specular) return true;
  return false;
}

namespace {

bool rgb_nonzero(const Rgba& c) {
  return c.r != 0 || c.g != 0 || c.b != 0;
}

SidePlan plan_side(const Scene& s, const Material& m, bool specialize) {
  SidePlan p;
  p.emissive = !specialize || rgb_nonzero(m.emissive);
  p.global_ambient = !specialize || (rgb_nonzero(s.global_ambient) && rgb_nonzero(m.ambient));
  for (const Light& l : s.lights) {
    LightPlan lp;
    lp.point = !l.at_infinity();
    lp.attenuated = lp.point && (!specialize || l.attenuation != glm::dvec3(1, 0, 0));
    lp.spot = !specialize || l.spot.has_value();
    lp.ambient = !specialize || (rgb_nonzero(l.ambient) && rgb_nonzero(m.ambient));
    lp.diffuse = !specialize || (rgb_nonzero(l.diffuse) && rgb_nonzero(m.diffuse));
    lp.specular = !specialize || (rgb_nonzero(l.specular) && rgb_nonzero(m.specular));
    p.lights.push_back(lp);
  }
  return p;
}

// Whether a light's terms read its direction l: n.l, the highlight and the spot's cone do;
// its ambient term alone does not.
bool needs_direction(const LightPlan& l) {
  return l.diffuse || l.specular || l.spot;
}

// Whether they read the lit point (and through a point light's fallback, the normal): a point
// light's direction or distance.
bool needs_point(const LightPlan& l) {
  return l.point && (needs_direction(l) || l.attenuated);
}

// "Front" or "Back": the material uniforms' infix.
std::string shade_function(const ShaderPlan& plan, const SidePlan& side, const std::string& name) {
  std::ostringstream o;
  const std::string u = "meshlit" + name;
  o << "vec3 meshlitShade" << name << "(vec3 P, vec3 n) {\n  vec3 c = vec3(0.0);\n";
  if (side.emissive) o << "  c += " << u << "Emissive;\n";
  if (side.global_ambient) o << "  c += " << u << "GlobalAmbient;\n";
  if (side.any_specular()) o << "  vec3 v = meshlitViewVector(P, n);\n";
  for (std::size_t i = 0; i < side.lights.size(); ++i) {
    const LightPlan& l = side.lights[i];
    if (!l.ambient && !l.diffuse && !l.specular) continue;
    const std::string k = "[" + std::to_string(i) + "]";
    o << "  {  // light " << i << (l.point ? ": point" : ": at infinity")
      << (l.attenuated ? ", attenuated" : "") << (l.spot ? ", spot" : "") << "\n";
    // An ambient-only light needs no direction, nor its distance unless it is attenuated.
    if (l.point && (needs_direction(l) || l.attenuated)) {
      o << "    vec4 ld = meshlitPointLight(meshlitLightPosition" << k << ", P, n);\n";
      if (needs_direction(l)) o << "    vec3 l = ld.xyz;\n";
    } else if (needs_direction(l)) {
      o << "    vec3 l = meshlitLightPosition" << k << ";\n";
    }
    std::string factor;
    if (l.attenuated) factor = "meshlitAttenuation(meshlitLightAttenuation" + k + ", ld.w)";
    if (l.spot)
      factor += std::string(factor.empty() ? "" : " * ") + "meshlitSpot(l, meshlitSpotDirection" +
                k + ", meshlitSpotCosCutoff" + k + ", meshlitSpotExponent" + k + ")";
    if (l.diffuse || l.specular) o << "    float nl = dot(n, l);\n";
    o << "    vec3 term = vec3(0.0);\n";
    if (l.ambient) o << "    term += " << u << "LightAmbient" << k << ";\n";
    if (l.diffuse) o << "    term += max(nl, 0.0) * " << u << "LightDiffuse" << k << ";\n";
    if (l.specular)
      o << "    if (nl > 0.0) term += meshlitSpecular(n, l, v, " << u << "Shininess) * " << u
        << "LightSpecular" << k << ";\n";
    o << "    c += " << (factor.empty() ? "" : factor + " * ") << "term;\n  }\n";
  }
  o << "  return c;\n}\n";
  (void)plan;
  return o.str();
}

// A side's uniforms. The colour products (a_m·A_global, and per light a_m·a_i, d_m·d_i, s_m·s_i)
// are formed in double on the CPU (vtk_scene.cpp): a light brighter than float's range times a
// material channel of 0 made 0 * inf = NaN on the GPU.
void side_uniforms(const SidePlan& side, const std::string& name, const std::string& arr,
                   std::ostringstream& o) {
  bool ambient = false, diffuse = false, specular = false;
  for (const LightPlan& l : side.lights) {
    ambient = ambient || l.ambient;
    diffuse = diffuse || l.diffuse;
    specular = specular || l.specular;
  }
  const std::string u = "uniform vec3 meshlit" + name;
  if (side.emissive) o << u << "Emissive;\n";
  if (side.global_ambient) o << u << "GlobalAmbient;\n";
  if (ambient) o << u << "LightAmbient" << arr << ";\n";
  if (diffuse) o << u << "LightDiffuse" << arr << ";\n";
  if (specular)
    o << u << "LightSpecular" << arr << ";\nuniform float meshlit" << name << "Shininess;\n";
}

// Uniform declarations and the term functions the plan needs, for the stage that lights.
std::string declarations(const ShaderPlan& plan) {
  std::ostringstream o;
  const std::size_t n = plan.light_count;
  const std::string arr = "[" + std::to_string(n) + "]";
  bool point = false, attenuated = false, spot = false, specular = false;
  for (const SidePlan* side : {&plan.front, &plan.back}) {
    if (side == &plan.back && !plan.two_sided) continue;
    for (const LightPlan& l : side->lights) {
      if (!l.ambient && !l.diffuse && !l.specular) continue;  // no term: nothing of it is used
      point = point || needs_point(l);
      attenuated = attenuated || l.attenuated;
      spot = spot || l.spot;
      specular = specular || l.specular;
    }
  }
  o << "// meshlit: " << n << " light(s)\n";
  if (n > 0)
    o << "uniform vec3 meshlitLightPosition" << arr
      << ";  // eye coords: a point, or the unit direction to it\n";
  if (attenuated) o << "uniform vec4 meshlitLightAttenuation" << arr << ";  // a, b, c, floor\n";
  if (spot)
    o << "uniform vec3 meshlitSpotDirection" << arr << ";\nuniform float meshlitSpotCosCutoff"
      << arr << ";\nuniform float meshlitSpotExponent" << arr << ";\n";
  side_uniforms(plan.front, "Front", arr, o);
  if (plan.two_sided) side_uniforms(plan.back, "Back", arr, o);
  // Eye-space distance within which float cannot tell P from a point light or the eye.
  if (point || specular) o << "uniform float meshlitAtPoint;\n";
  o << glsl::safe_normalize;
  if (specular || spot) {
    char band[64];  // model.hpp's constant, written once: the GLSL takes it from here
    std::snprintf(band, sizeof band, "const float meshlitUnitPowerBand = %.17g;\n",
                  kUnitPowerFloat);
    o << band << glsl::unit_power;
  }
  if (specular)
    o << glsl::view_vector
      << (plan.highlight == Highlight::blinn ? glsl::specular_blinn : glsl::specular_phong);
  if (point) o << glsl::point_light_vector;
  if (attenuated) o << glsl::attenuation;
  if (spot) o << glsl::spot;
  o << shade_function(plan, plan.front, "Front");
  if (plan.two_sided) o << shade_function(plan, plan.back, "Back");
  return o.str();
}

// The alpha of each side: its diffuse alpha.
std::string side_colour(const ShaderPlan& plan, const std::string& name, const std::string& p,
                        const std::string& n) {
  const SidePlan& side = name == "Front" ? plan.front : plan.back;
  bool diffuse = false;
  for (const LightPlan& l : side.lights) diffuse = diffuse || l.diffuse;
  (void)diffuse;
  return "vec4(clamp(meshlitShade" + name + "(" + p + ", " + n + "), 0.0, 1.0), meshlit" + name +
         "Alpha)";
}

// Whether a side's shade function reads the lit point P: the view vector (a highlight) and
// point lights do; directional lights without highlights do not.
bool uses_position(const SidePlan& side) {
  if (side.any_specular()) return true;
  for (const LightPlan& l : side.lights)
    if ((l.ambient || l.diffuse || l.specular) && needs_point(l)) return true;
  return false;
}

// Whether it reads the normal n: the n.l of diffuse and highlights, and a point light's
// fallback direction; emissive, global and directional ambient terms do not.
bool uses_normal(const SidePlan& side) {
  for (const LightPlan& l : side.lights)
    if (l.diffuse || l.specular || (l.ambient && needs_point(l))) return true;
  return false;
}

bool plan_uses_position(const ShaderPlan& plan) {
  return uses_position(plan.front) || (plan.two_sided && uses_position(plan.back));
}

bool plan_uses_normal(const ShaderPlan& plan) {
  return uses_normal(plan.front) || (plan.two_sided && uses_normal(plan.back));
}

// Flat shading's face: the per-face values a plan reads, and its lit point and normal from them,
// for triangle `id` (gl_PrimitiveIDIn in a geometry stage, gl_PrimitiveID per fragment) whose
// first vertex in eye coordinates is `first`. One text for both ways, so that both compute the
// same bits. What the plan's terms do not read is not fetched: a constant stands in.
struct FlatFace {
  std::string decl, body, p = "vec3(0.0)", n = "vec3(0.0)";
};
FlatFace flat_face(const ShaderPlan& plan, const std::string& id, const std::string& first) {
  const bool position = plan_uses_position(plan), normal_used = plan_uses_normal(plan);
  FlatFace f;
  if (normal_used || position) f.decl += glsl::face_values;
  if (normal_used) {
    f.decl += "uniform mat3 meshlitNormalMatrix;\n";
    f.body += "  vec3 meshlitN = meshlitNormalize(meshlitNormalMatrix * meshlitFaceNormal(" + id +
              "));\n";
    f.n = "meshlitN";
  }
  if (position) {
    f.decl += std::string(glsl::face_centroid) + "uniform mat3 meshlitModelViewLinear;\n";
    f.body += "  vec3 meshlitP = " + first + " + meshlitModelViewLinear * " +
              "meshlitFaceCentroidOffset(" + id + ");\n";
    f.p = "meshlitP";
  }
  return f;
}

}  // namespace

ShaderPlan plan_shader(const Scene& scene, const Material& front, const Material& back,
                       bool specialize) {
  ShaderPlan p;
  p.shading = scene.shading;
  p.highlight = scene.specular;
  p.two_sided = scene.two_sided;
  p.light_count = scene.lights.size();
  p.front = plan_side(scene, front, specialize);
  if (p.two_sided) p.back = plan_side(scene, back, specialize);
  // As the GPU gets alpha: in float, where 1e-50 is 0.
  p.discards_clear_fragments = !specialize || float(front.diffuse.a) <= 0 ||
                               (p.two_sided && float(back.diffuse.a) <= 0);
  return p;
}

bool flat_lit_per_fragment(std::size_t triangles, int width, int height) {
  return 2.0 * double(triangles) > double(width) * double(height);
}

double normal_matrix_scale(const glm::dmat3& nm) {
  double largest = 0;
  for (int c = 0; c < 3; ++c)
    for (int r = 0; r < 3; ++r) largest = std::max(largest, std::abs(nm[c][r]));
  if (!(largest > 0) || !std::isfinite(largest)) return 1;
  if (largest >= 0x1p-100 && largest <= 0x1p100) return 1;
  return std::ldexp(1.0, -std::ilogb(largest));
}

std::vector<std::string> plan_uniforms(const ShaderPlan& plan) {
  std::vector<std::string> u;
  // (the declarations above are the source of truth; this mirrors them for the tests)
  const std::string d = declarations(plan);
  std::istringstream in(d);
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("uniform ", 0) != 0) continue;
    std::istringstream w(line);
    std::string kw, type, name;
    w >> kw >> type >> name;
    name = name.substr(0, name.find_first_of("[;"));
    u.push_back(name);
  }
  u.push_back("meshlitFrontAlpha");
  if (plan.two_sided) u.push_back("meshlitBackAlpha");
  if (plan.two_sided || (plan.shading == Shading::phong && plan.fold_fallback))
    u.push_back("meshlitMirrored");
  if (plan.shading == Shading::flat) {
    if (plan_uses_normal(plan) || plan_uses_position(plan)) u.push_back("meshlitFaceValues");
    if (plan_uses_normal(plan)) u.push_back("meshlitNormalMatrix");
  } else if (plan.own_normal_matrix && plan_uses_normal(plan)) {
    u.push_back("meshlitNormalMatrix");
    if (plan_uses_position(plan)) u.push_back("meshlitModelViewLinear");
  }
  return u;
}

std::vector<ShaderReplacement> shader_replacements(const ShaderPlan& plan) {
  std::vector<ShaderReplacement> r;
  if (!plan.discards_clear_fragments)  // VTK 9.1's vtkPolyDataFS.glsl, word for word
    r.push_back({false, "  if (gl_FragData[0].a <= 0.0)\n    {\n    discard;\n    }\n", ""});
  const std::string decl = declarations(plan);
  std::string alpha = "uniform float meshlitFrontAlpha;\n";
  if (plan.two_sided) alpha += "uniform float meshlitBackAlpha;\nuniform int meshlitMirrored;\n";
  // A face is turned away when it runs clockwise on screen; a mirroring model matrix swaps that.
  const std::string front_facing =
      plan.two_sided ? "(gl_FrontFacing != (meshlitMirrored != 0))" : "true";

  if (plan.shading == Shading::flat && plan.flat_per_fragment) {
    // Lit in the fragment shader, by the fragment's triangle (gl_PrimitiveID): the same values
    // and the same expression as the geometry stage below, so the same colour to the bit. The
    // lit point starts from the triangle's first vertex, which reaches every fragment as a flat
    // varying: the mapper draws with the first vertex provoking (FaceValuesMapper).
    std::string fs;
    if (plan_uses_position(plan)) {
      fs += "flat in vec3 meshlitFirstVC;\n";
      r.push_back({true, "//VTK::PositionVC::Dec",
                   "//VTK::PositionVC::Dec\nflat out vec3 meshlitFirstVC;\n"});
      r.push_back({true, "//VTK::PositionVC::Impl",
                   "//VTK::PositionVC::Impl\n  meshlitFirstVC = vertexVCVSOutput.xyz;\n"});
    }
    const FlatFace face = flat_face(plan, "gl_PrimitiveID", "meshlitFirstVC");
    r.push_back(
        {false, "//VTK::Normal::Dec", "//VTK::Normal::Dec\n" + fs + face.decl + alpha + decl});
    r.push_back({false, "//VTK::Normal::Impl", ""});
    const std::string &p = face.p, &n = face.n;
    // Two-sided: only the side the fragment shows is lit.
    const std::string body =
        face.body + "  gl_FragData[0] = " +
        (plan.two_sided ? front_facing + " ? " + side_colour(plan, "Front", p, n) + " : " +
                              side_colour(plan, "Back", p, "-" + n)
                        : side_colour(plan, "Front", p, n)) +
        ";\n";
    r.push_back({false, "//VTK::Light::Impl", body});
    return r;
  }
  if (plan.shading == Shading::flat) {
    // Once per triangle, in a geometry shader: the vertices are shared between faces, so the
    // face's values come by the triangle's index (gl_PrimitiveIDIn) from a texture buffer, and
    // the point lit is the face's centroid, its first vertex (every fan triangle's first) plus
    // the offset. The colours reach the fragments unchanged (flat varyings).
    const FlatFace face = flat_face(plan, "gl_PrimitiveIDIn", "vertexVCVSOutput[0].xyz");
    const std::string &p = face.p, &n = face.n;
    std::string gs = "//VTK::System::Dec\n";
    if (plan.two_sided) gs += "#define MESHLIT_TWO_SIDED\n";
    gs += glsl::flat_triangle;
    gs += face.decl + alpha + decl + "void main() {\n" + face.body;
    gs += "  meshlitEmitTriangle(" + side_colour(plan, "Front", p, n) +
          (plan.two_sided ? ",\n      " + side_colour(plan, "Back", p, "-" + n) : "") + ");\n}\n";
    r.push_back({false, "", gs, true});
    // VTK renames the fragment shader's VSOutput inputs to GSOutput when a geometry shader is
    // there.
    std::string in = "flat in vec4 meshlitColourFrontVSOutput;\n";
    if (plan.two_sided) in += "flat in vec4 meshlitColourBackVSOutput;\nuniform int meshlitMirrored;\n";
    r.push_back({false, "//VTK::Normal::Dec", "//VTK::Normal::Dec\n" + in});
    r.push_back({false, "//VTK::Normal::Impl", ""});
    r.push_back({false, "//VTK::Light::Impl",
                 plan.two_sided ? "  gl_FragData[0] = " + front_facing +
                                      " ? meshlitColourFrontVSOutput : meshlitColourBackVSOutput;\n"
                                : "  gl_FragData[0] = meshlitColourFrontVSOutput;\n"});
    return r;
  }
  if (plan.shading == Shading::phong) {
    // The fold fallback below needs meshlitMirrored one-sided too.
    const std::string mirrored =
        plan.two_sided || !plan.fold_fallback ? "" : "uniform int meshlitMirrored;\n";
    r.push_back({false, "//VTK::Normal::Dec", "//VTK::Normal::Dec\n" + alpha + mirrored + decl});
    // VTK's own fragment normal code turns back faces' normals round: one-sided lighting must
    // not, so it is replaced. Where the interpolated normal vanishes (a fold), the face normal:
    // cross(dFdx, dFdy) faces the eye, and the face's own normal (its winding's, through the
    // inverse transpose) does so where it runs counter-clockwise on screen, which a mirroring
    // model matrix swaps.
    std::string normal =
        "  vec3 meshlitP = vertexVCVSOutput.xyz;\n"
        // Unit at every vertex (the vertex shader's doing), so its square cannot overflow and
        // the plain normalization is enough (cheaper per fragment than meshlitNormalize).
        "  float meshlitNN = dot(normalVCVSOutput, normalVCVSOutput);\n"
        "  vec3 meshlitN =\n"
        "      meshlitNN > 0.0 ? normalVCVSOutput * inversesqrt(meshlitNN) : vec3(0.0);\n";
    if (plan.fold_fallback)
      normal +=
          "  if (meshlitN == vec3(0.0)) {\n"
          "    meshlitN = meshlitNormalize(\n"
          "        cross(meshlitNormalize(dFdx(meshlitP)), meshlitNormalize(dFdy(meshlitP))));\n"
          "    if (gl_FrontFacing == (meshlitMirrored != 0)) meshlitN = -meshlitN;\n"
          "  }\n";
    normal += "  bool meshlitFront = " + front_facing + ";\n";
    r.push_back({false, "//VTK::Normal::Impl", normal});
    // Each vertex's eye normal made unit before it is interpolated, as the contract has it (and
    // so that the interpolator's n/w stays in float: at a scale of 1e-20, w is 5e-20 and n 1e20).
    if (plan.own_normal_matrix)
      r.push_back({true, "//VTK::Normal::Dec", "//VTK::Normal::Dec\nuniform mat3 meshlitNormalMatrix;\n"});
    r.push_back({true, "//VTK::Normal::Impl",
                 "//VTK::Normal::Impl\n" +
                     std::string(plan.own_normal_matrix ? "  normalVCVSOutput = meshlitNormalMatrix * normalMC;\n" : "") +
                 "  {\n"
                 "    vec3 meshlitV = normalVCVSOutput;\n"
                 "    float meshlitM =\n"
                 "        max(max(abs(meshlitV.x), abs(meshlitV.y)), abs(meshlitV.z));\n"
                 "    if (meshlitM > 0.0) {\n"
                 "      meshlitV /= meshlitM;\n"
                 "      normalVCVSOutput = meshlitV * inversesqrt(dot(meshlitV, meshlitV));\n"
                 "    }\n"
                 "  }\n"});
    std::string light =
        "  gl_FragData[0] = meshlitFront ? " + side_colour(plan, "Front", "meshlitP", "meshlitN");
    light += plan.two_sided ? " : " + side_colour(plan, "Back", "meshlitP", "-meshlitN") + ";\n"
                            : " : vec4(0.0);\n";
    r.push_back({false, "//VTK::Light::Impl", light});
    return r;
  }
  // Gouraud: light in the vertex shader, after VTK has computed the vertex position and normal
  // in eye coordinates, and hand the colours to the fragments.
  std::string out = "out vec4 meshlitColourFront;\n";
  std::string in = "in vec4 meshlitColourFront;\n";
  if (plan.two_sided) {
    out += "out vec4 meshlitColourBack;\n";
    in += "in vec4 meshlitColourBack;\n";
  }
  r.push_back({true, "//VTK::Normal::Dec",
               "//VTK::Normal::Dec\n" + out + alpha + decl +
                   (plan.own_normal_matrix ? "uniform mat3 meshlitNormalMatrix;\n" : "")});
  if (plan.own_normal_matrix)
    r.push_back({true, "//VTK::Normal::Impl",
                 "//VTK::Normal::Impl\n  normalVCVSOutput = meshlitNormalMatrix * normalMC;\n"});
  std::string vs =
      "//VTK::PositionVC::Impl\n  {\n    vec3 meshlitN = meshlitNormalize(normalVCVSOutput);\n";
  vs += "    meshlitColourFront = " + side_colour(plan, "Front", "vertexVCVSOutput.xyz", "meshlitN") + ";\n";
  if (plan.two_sided)
    vs += "    meshlitColourBack = " + side_colour(plan, "Back", "vertexVCVSOutput.xyz", "-meshlitN") + ";\n";
  vs += "  }\n";
  r.push_back({true, "//VTK::PositionVC::Impl", vs});
  r.push_back(
      {false, "//VTK::Normal::Dec",
       "//VTK::Normal::Dec\n" + in + (plan.two_sided ? "uniform int meshlitMirrored;\n" : "")});
  r.push_back({false, "//VTK::Normal::Impl", ""});
  r.push_back({false, "//VTK::Light::Impl",
               plan.two_sided ? "  gl_FragData[0] = " + front_facing +
                                    " ? meshlitColourFront : meshlitColourBack;\n"
                              : "  gl_FragData[0] = meshlitColourFront;\n"});
  return r;
}

}  // namespace meshlit
