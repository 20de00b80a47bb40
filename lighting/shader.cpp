#include "lighting/shader.hpp"

#include <sstream>

#include "lighting/glsl_snippets.hpp"  // generated from lighting/glsl/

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

// "Front" or "Back": the material uniforms' infix.
std::string shade_function(const ShaderPlan& plan, const SidePlan& side, const std::string& name) {
  std::ostringstream o;
  const std::string u = "meshlit" + name;
  o << "vec3 meshlitShade" << name << "(vec3 P, vec3 n) {\n  vec3 c = vec3(0.0);\n";
  if (side.emissive) o << "  c += " << u << "Emissive;\n";
  if (side.global_ambient) o << "  c += " << u << "Ambient.rgb * meshlitGlobalAmbient;\n";
  if (side.any_specular()) o << "  vec3 v = meshlitViewVector(P, n);\n";
  for (std::size_t i = 0; i < side.lights.size(); ++i) {
    const LightPlan& l = side.lights[i];
    if (!l.ambient && !l.diffuse && !l.specular) continue;
    const std::string k = "[" + std::to_string(i) + "]";
    o << "  {  // light " << i << (l.point ? ": point" : ": at infinity")
      << (l.attenuated ? ", attenuated" : "") << (l.spot ? ", spot" : "") << "\n";
    if (l.point) {
      o << "    vec4 ld = meshlitPointLight(meshlitLightPosition" << k << ", P, n);\n";
      o << "    vec3 l = ld.xyz;\n";
    } else {
      o << "    vec3 l = meshlitLightPosition" << k << ";\n";
    }
    std::string factor;
    if (l.attenuated) factor = "meshlitAttenuation(meshlitLightAttenuation" + k + ", ld.w)";
    if (l.spot)
      factor += std::string(factor.empty() ? "" : " * ") + "meshlitSpot(l, meshlitSpotDirection" +
                k + ", meshlitSpotCosCutoff" + k + ", meshlitSpotExponent" + k + ")";
    if (l.diffuse || l.specular) o << "    float nl = dot(n, l);\n";
    o << "    vec3 term = vec3(0.0);\n";
    if (l.ambient) o << "    term += " << u << "Ambient.rgb * meshlitLightAmbient" << k << ";\n";
    if (l.diffuse)
      o << "    term += max(nl, 0.0) * " << u << "Diffuse.rgb * meshlitLightDiffuse" << k << ";\n";
    if (l.specular)
      o << "    if (nl > 0.0) term += meshlitSpecular(n, l, v, " << u << "Shininess) * " << u
        << "Specular.rgb * meshlitLightSpecular" << k << ";\n";
    o << "    c += " << (factor.empty() ? "" : factor + " * ") << "term;\n  }\n";
  }
  o << "  return c;\n}\n";
  (void)plan;
  return o.str();
}

void side_uniforms(const SidePlan& side, const std::string& name, std::vector<std::string>& u) {
  bool ambient = side.global_ambient, diffuse = false, specular = false;
  for (const LightPlan& l : side.lights) {
    ambient = ambient || l.ambient;
    diffuse = diffuse || l.diffuse;
    specular = specular || l.specular;
  }
  if (side.emissive) u.push_back("meshlit" + name + "Emissive");
  if (ambient) u.push_back("meshlit" + name + "Ambient");
  if (diffuse) u.push_back("meshlit" + name + "Diffuse");
  if (specular) {
    u.push_back("meshlit" + name + "Specular");
    u.push_back("meshlit" + name + "Shininess");
  }
}

// Uniform declarations and the term functions the plan needs, for the stage that lights.
std::string declarations(const ShaderPlan& plan) {
  std::ostringstream o;
  const std::size_t n = plan.light_count;
  const std::string arr = "[" + std::to_string(n) + "]";
  bool point = false, attenuated = false, spot = false, ambient = false, diffuse = false,
       specular = false,
       global_ambient = plan.front.global_ambient || (plan.two_sided && plan.back.global_ambient);
  for (const SidePlan* side : {&plan.front, &plan.back}) {
    if (side == &plan.back && !plan.two_sided) continue;
    for (const LightPlan& l : side->lights) {
      point = point || l.point;
      attenuated = attenuated || l.attenuated;
      spot = spot || l.spot;
      ambient = ambient || l.ambient;
      diffuse = diffuse || l.diffuse;
      specular = specular || l.specular;
    }
  }
  o << "// meshlit: " << n << " light(s)\n";
  if (n > 0)
    o << "uniform vec3 meshlitLightPosition" << arr
      << ";  // eye coords: a point, or the unit direction to it\n";
  if (ambient) o << "uniform vec3 meshlitLightAmbient" << arr << ";\n";
  if (diffuse) o << "uniform vec3 meshlitLightDiffuse" << arr << ";\n";
  if (specular) o << "uniform vec3 meshlitLightSpecular" << arr << ";\n";
  if (attenuated) o << "uniform vec3 meshlitLightAttenuation" << arr << ";\n";
  if (spot)
    o << "uniform vec3 meshlitSpotDirection" << arr << ";\nuniform float meshlitSpotCosCutoff"
      << arr << ";\nuniform float meshlitSpotExponent" << arr << ";\n";
  if (global_ambient) o << "uniform vec3 meshlitGlobalAmbient;\n";
  std::vector<std::string> mats;
  side_uniforms(plan.front, "Front", mats);
  if (plan.two_sided) side_uniforms(plan.back, "Back", mats);
  for (const std::string& m : mats) {
    const bool scalar = m.size() > 9 && m.compare(m.size() - 9, 9, "Shininess") == 0;
    const bool rgb = m.size() > 8 && m.compare(m.size() - 8, 8, "Emissive") == 0;
    o << "uniform " << (scalar ? "float " : rgb ? "vec3 " : "vec4 ") << m << ";\n";
  }
  o << glsl::safe_normalize;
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
    if (l.point && (l.ambient || l.diffuse || l.specular)) return true;
  return false;
}

// Whether it reads the normal n: the n.l of diffuse and highlights, and a point light's
// fallback direction; emissive, global and directional ambient terms do not.
bool uses_normal(const SidePlan& side) {
  for (const LightPlan& l : side.lights)
    if (l.diffuse || l.specular || (l.point && l.ambient)) return true;
  return false;
}

bool plan_uses_position(const ShaderPlan& plan) {
  return uses_position(plan.front) || (plan.two_sided && uses_position(plan.back));
}

bool plan_uses_normal(const ShaderPlan& plan) {
  return uses_normal(plan.front) || (plan.two_sided && uses_normal(plan.back));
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
  return p;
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
  if (plan.two_sided) {
    u.push_back("meshlitBackAlpha");
    u.push_back("meshlitMirrored");
  }
  if (plan.shading == Shading::flat) {
    if (plan_uses_normal(plan) || plan_uses_position(plan)) u.push_back("meshlitFaceValues");
    if (plan_uses_normal(plan)) u.push_back("meshlitNormalMatrix");
    if (plan_uses_position(plan)) u.push_back("meshlitModelViewLinear");
  }
  return u;
}

std::vector<ShaderReplacement> shader_replacements(const ShaderPlan& plan) {
  std::vector<ShaderReplacement> r;
  const std::string decl = declarations(plan);
  std::string alpha = "uniform float meshlitFrontAlpha;\n";
  if (plan.two_sided) alpha += "uniform float meshlitBackAlpha;\nuniform int meshlitMirrored;\n";
  // A face is turned away when it runs clockwise on screen; a mirroring model matrix swaps that.
  const std::string front_facing =
      plan.two_sided ? "(gl_FrontFacing != (meshlitMirrored != 0))" : "true";

  if (plan.shading == Shading::flat) {
    // Once per triangle, in a geometry shader: the vertices are shared between faces, so the
    // face's values come by the triangle's index (gl_PrimitiveIDIn) from a texture buffer, and
    // the point lit is the face's centroid, its first vertex (every fan triangle's first) plus
    // the offset. The colours reach the fragments unchanged (flat varyings).
    const bool position = plan_uses_position(plan), normal_used = plan_uses_normal(plan);
    std::string gs = "//VTK::System::Dec\n";
    if (plan.two_sided) gs += "#define MESHLIT_TWO_SIDED\n";
    gs += glsl::flat_triangle;
    if (normal_used || position) gs += glsl::face_values;
    if (normal_used) gs += "uniform mat3 meshlitNormalMatrix;\n";
    if (position) gs += std::string(glsl::face_centroid) + "uniform mat3 meshlitModelViewLinear;\n";
    gs += alpha + decl + "void main() {\n";
    // What the plan's terms do not read is not fetched: a constant stands in.
    std::string p = "vec3(0.0)", n = "vec3(0.0)";
    if (normal_used) {
      gs += "  vec3 meshlitN = meshlitNormalize(meshlitNormalMatrix * "
            "meshlitFaceNormal(gl_PrimitiveIDIn));\n";
      n = "meshlitN";
    }
    if (position) {
      gs += "  vec3 meshlitP = vertexVCVSOutput[0].xyz + meshlitModelViewLinear * "
            "meshlitFaceCentroidOffset(gl_PrimitiveIDIn);\n";
      p = "meshlitP";
    }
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
    r.push_back({false, "//VTK::Normal::Dec", "//VTK::Normal::Dec\n" + alpha + decl});
    // VTK's own fragment normal code turns back faces' normals round: one-sided lighting must
    // not, so it is replaced. Where the interpolated normal vanishes (a fold), the face normal.
    std::string normal =
        "  vec3 meshlitP = vertexVCVSOutput.xyz;\n"
        "  vec3 meshlitN = meshlitNormalize(normalVCVSOutput);\n"
        "  if (meshlitN == vec3(0.0)) {\n"
        "    meshlitN = meshlitNormalize(cross(dFdx(meshlitP), dFdy(meshlitP)));\n"
        "    if (!gl_FrontFacing) meshlitN = -meshlitN;\n"
        "  }\n"
        "  bool meshlitFront = " +
        front_facing + ";\n";
    r.push_back({false, "//VTK::Normal::Impl", normal});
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
  r.push_back({true, "//VTK::Normal::Dec", "//VTK::Normal::Dec\n" + out + alpha + decl});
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
