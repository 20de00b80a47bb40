#include "lighting/scene_json.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <initializer_list>
#include <memory>
#include <unordered_set>

#include <glm/mat3x3.hpp>
#include <glm/matrix.hpp>
#include <glm/vec2.hpp>
#include <nlohmann/json.hpp>

#include "lighting/camera.hpp"
#include "lighting/model.hpp"
#include "meshio/errors.hpp"
#include "meshio/read.hpp"

namespace meshlit {

Light headlight() {
  Light l;
  l.frame = LightFrame::camera;
  return l;
}

Material resolve(const Material& base, const MaterialOverrides& over) {
  Material m = base;
  if (over.ambient) m.ambient = *over.ambient;
  if (over.diffuse) m.diffuse = *over.diffuse;
  if (over.specular) m.specular = *over.specular;
  if (over.emissive) m.emissive = *over.emissive;
  if (over.shininess) m.shininess = *over.shininess;
  return m;
}

MaterialOverrides layered(const MaterialOverrides& under, const MaterialOverrides& over) {
  MaterialOverrides m = under;
  if (over.ambient) m.ambient = over.ambient;
  if (over.diffuse) m.diffuse = over.diffuse;
  if (over.specular) m.specular = over.specular;
  if (over.emissive) m.emissive = over.emissive;
  if (over.shininess) m.shininess = over.shininess;
  return m;
}

namespace {

using Json = nlohmann::json;

// A JSON value with the path that leads to it, for errors.
class Node {
 public:
  Node(const Json& j, std::string path, const std::string& file)
      : j_(j), path_(std::move(path)), file_(file) {}

  [[noreturn]] void fail(const std::string& expected) const {
    throw InputError(file_, path_.empty() ? "(top level)" : path_,
                     "expected " + expected + ", found " + describe());
  }
  std::string describe() const {
    if (j_.is_null()) return "null";
    if (j_.is_boolean()) return j_.get<bool>() ? "true" : "false";
    if (j_.is_number()) return j_.dump();
    if (j_.is_string()) return "the string " + j_.dump();
    if (j_.is_array()) return "an array of " + std::to_string(j_.size());
    return "an object";
  }
  const std::string& path() const { return path_; }

  // An object whose keys are all among `allowed`.
  void object(std::initializer_list<const char*> allowed) const {
    if (!j_.is_object()) fail("an object");
    for (auto it = j_.begin(); it != j_.end(); ++it) {
      bool known = false;
      for (const char* k : allowed) known = known || it.key() == k;
      if (!known) {
        std::string keys;
        for (const char* k : allowed) keys += std::string(keys.empty() ? "" : ", ") + k;
        // A key is named in the path up to 40 bytes: a hostile file's 10 MB key would
        // otherwise make the one-line error 10 MB long.
        std::string key = it.key();
        if (key.size() > 40) {
          std::size_t cut = 40;
          while (cut > 0 && (static_cast<unsigned char>(key[cut]) & 0xC0) == 0x80) --cut;
          key = key.substr(0, cut) + "... (" + std::to_string(it.key().size()) + " bytes)";
        }
        throw InputError(file_, child_path(key), "unknown key (expected one of: " + keys + ")");
      }
    }
  }
  bool has(const char* key) const { return j_.contains(key); }
  Node at(const char* key) const { return Node(j_.at(key), child_path(key), file_); }
  Node at(std::size_t i) const {
    return Node(j_.at(i), path_ + "[" + std::to_string(i) + "]", file_);
  }
  std::size_t array(std::size_t min, std::size_t max, const std::string& what) const {
    if (!j_.is_array() || j_.size() < min || j_.size() > max) fail(what);
    return j_.size();
  }

  double number(double lo, double hi, const std::string& range) const {
    if (!j_.is_number()) fail("a number " + range);
    const double v = j_.get<double>();
    if (!std::isfinite(v)) fail("a finite number " + range);
    if (!(v >= lo && v <= hi)) fail("a number " + range);
    return v;
  }
  double number_above(double lo, const std::string& range) const {  // strictly greater
    const double v = number(-HUGE_VAL, HUGE_VAL, range);
    if (!(v > lo)) fail("a number " + range);
    return v;
  }
  int integer(int lo, int hi) const {
    const std::string range = "from " + std::to_string(lo) + " to " + std::to_string(hi);
    const double v = number(lo, hi, "(a whole number " + range + ")");
    if (v != std::floor(v)) fail("a whole number " + range);
    return int(v);
  }
  bool boolean() const {
    if (!j_.is_boolean()) fail("true or false");
    return j_.get<bool>();
  }
  std::string string() const {
    if (!j_.is_string()) fail("a string");
    return j_.get<std::string>();
  }
  template <class E>
  E choice(std::initializer_list<std::pair<const char*, E>> options) const {
    std::string names;
    for (auto& [n, v] : options)
      names += std::string(names.empty() ? "" : " or ") + "\"" + n + "\"";
    if (!j_.is_string()) fail(names);
    const std::string s = j_.get<std::string>();
    for (auto& [n, v] : options)
      if (s == n) return v;
    fail(names);
  }
  // A vector of n numbers, each within [lo, hi].
  template <int N>
  glm::vec<N, double> vec(double lo, double hi, const std::string& what) const {
    const std::string expected = std::to_string(N) + " numbers " + what;
    if (!j_.is_array() || j_.size() != std::size_t(N)) fail("an array of " + expected);
    glm::vec<N, double> v;
    for (int i = 0; i < N; ++i) v[i] = at(std::size_t(i)).number(lo, hi, what);
    return v;
  }

 private:
  std::string child_path(const std::string& key) const {
    return path_.empty() ? key : path_ + "." + key;
  }
  const Json& j_;
  std::string path_;
  const std::string& file_;
};

constexpr double kInf = HUGE_VAL;

Rgba material_colour(const Node& n) {
  return n.vec<4>(0, 1, "in [0, 1]");
}
Rgba light_colour(const Node& n) {
  return n.vec<4>(0, kInf, ">= 0");
}

MaterialOverrides parse_material(const Node& n) {
  n.object({"ambient", "diffuse", "specular", "emissive", "shininess"});
  MaterialOverrides m;
  if (n.has("ambient")) m.ambient = material_colour(n.at("ambient"));
  if (n.has("diffuse")) m.diffuse = material_colour(n.at("diffuse"));
  if (n.has("specular")) m.specular = material_colour(n.at("specular"));
  if (n.has("emissive")) m.emissive = material_colour(n.at("emissive"));
  if (n.has("shininess")) m.shininess = n.at("shininess").number(0, kInf, ">= 0");
  return m;
}

Light parse_light(const Node& n) {
  n.object({"position", "frame", "ambient", "diffuse", "specular", "attenuation", "spot"});
  Light l;
  if (n.has("position")) {
    l.position = n.at("position").vec<4>(-kInf, kInf, "(x, y, z, w)");
    if (l.position.w == 0 && l.position.x == 0 && l.position.y == 0 && l.position.z == 0)
      n.at("position").fail("a non-zero direction for a light at infinity (w = 0)");
    // The contract bounds the mesh, not the lights: a point light may be as far as double
    // holds it once divided through by w (vtk_scene.cpp draws one far beyond the mesh as the
    // direction and the fall-off it has over the whole mesh).
    if (l.position.w != 0) {
      const glm::dvec3 p = glm::dvec3(l.position) / l.position.w;
      if (!(std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z)))
        n.at("position").fail("x/w, y/w and z/w within double's range (w is too small)");
    }
  }
  if (n.has("frame"))
    l.frame = n.at("frame").choice<LightFrame>({{"camera", LightFrame::camera},
                                                {"world", LightFrame::world},
                                                {"object", LightFrame::object}});
  if (n.has("ambient")) l.ambient = light_colour(n.at("ambient"));
  if (n.has("diffuse")) l.diffuse = light_colour(n.at("diffuse"));
  if (n.has("specular")) l.specular = light_colour(n.at("specular"));
  if (n.has("attenuation")) {
    l.attenuation = n.at("attenuation").vec<3>(0, kInf, ">= 0");
    if (l.attenuation == glm::dvec3(0)) n.at("attenuation").fail("[a, b, c] not all 0");
  }
  if (n.has("spot")) {
    const Node s = n.at("spot");
    s.object({"direction", "cutoff", "exponent"});
    Spotlight spot;
    if (s.has("direction")) {
      spot.direction = s.at("direction").vec<3>(-kInf, kInf, "(x, y, z)");
      if (spot.direction == glm::dvec3(0)) s.at("direction").fail("a non-zero direction");
    }
    if (s.has("cutoff")) spot.cutoff_degrees = s.at("cutoff").number(0, 90, "in [0, 90] (degrees)");
    if (s.has("exponent")) spot.exponent = s.at("exponent").number(0, kInf, ">= 0");
    l.spot = spot;
  }
  return l;
}

Camera parse_camera(const Node& n) {
  n.object({"position", "focal_point", "view_up", "view_angle", "clipping_range", "view",
            "azimuth", "elevation", "zoom"});
  Camera c;
  if (n.has("view"))
    c.view = n.at("view").choice<Camera::View>(
        {{"front", Camera::View::front}, {"back", Camera::View::back},
         {"left", Camera::View::left}, {"right", Camera::View::right},
         {"top", Camera::View::top}, {"bottom", Camera::View::bottom},
         {"iso", Camera::View::iso}});
  if (n.has("azimuth")) c.azimuth_degrees = n.at("azimuth").number(-kInf, kInf, "(degrees)");
  if (n.has("elevation"))
    c.elevation_degrees = n.at("elevation").number(-kInf, kInf, "(degrees)");
  if (n.has("zoom")) c.zoom = n.at("zoom").number_above(0, "> 0");
  if (n.has("position")) c.position = n.at("position").vec<3>(-kInf, kInf, "(x, y, z)");
  if (n.has("focal_point")) c.focal_point = n.at("focal_point").vec<3>(-kInf, kInf, "(x, y, z)");
  if (n.has("view_up")) {
    c.view_up = n.at("view_up").vec<3>(-kInf, kInf, "(x, y, z)");
    if (*c.view_up == glm::dvec3(0)) n.at("view_up").fail("a non-zero direction");
  }
  if (n.has("view_angle"))
    c.view_angle_degrees = n.at("view_angle").number(1, 179, "in [1, 179] (degrees)");
  if (n.has("clipping_range")) {
    const glm::dvec2 r = n.at("clipping_range").vec<2>(-kInf, kInf, "[near, far]");
    if (!(r.x > 0 && r.y > r.x)) n.at("clipping_range").fail("[near, far] with 0 < near < far");
    c.clipping_range = std::array<double, 2>{r.x, r.y};
  }
  // The camera's own limit (camera.hpp), not the mesh's 1e18: framing a mesh within 1e18
  // can put the camera well beyond it.
  auto within_reach = [&n](const char* key, const std::optional<glm::dvec3>& p) {
    if (p && !(std::max({std::abs(p->x), std::abs(p->y), std::abs(p->z)}) <= kMaxCameraCoordinate))
      n.at(key).fail("a point within 1e30 of the origin (rendering is single precision)");
  };
  within_reach("position", c.position);
  within_reach("focal_point", c.focal_point);
  if (c.position && c.focal_point && *c.position == *c.focal_point)
    n.at("focal_point").fail("a focal point away from the camera position");
  // VTK's camera keeps its focal point at least 1e-20 away, moving a nearer one along a
  // direction it no longer makes unit: the image was the background alone (a hunt).
  if (c.position && c.focal_point && glm::length(*c.focal_point - *c.position) < 1e-20)
    n.at("focal_point").fail("a focal point at least 1e-20 from the camera position (VTK's camera "
                             "would move a nearer one)");
  // On unit vectors (camera.hpp): the raw ones' cross product and lengths overflowed for a
  // view-up of 1e300 and underflowed for 1e-300, refusing both.
  if (c.position && c.focal_point && c.view_up &&
      view_up_parallel(*c.focal_point - *c.position, *c.view_up))
    n.at("view_up").fail("a view-up direction not parallel to the view direction (the sine of "
                         "the angle between them above 1e-9)");
  return c;
}

TransformStep parse_step(const Node& n) {
  n.object({"rotate", "translate", "scale"});
  TransformStep s;
  const int keys = int(n.has("rotate")) + int(n.has("translate")) + int(n.has("scale"));
  if (keys != 1) n.fail("an object with exactly one of rotate, translate, scale");
  if (n.has("rotate")) {
    s.kind = TransformStep::Kind::rotate;
    s.value = n.at("rotate").vec<4>(-kInf, kInf, "(degrees, axis x, y, z)");
    if (s.value.y == 0 && s.value.z == 0 && s.value.w == 0)
      n.at("rotate").fail("a non-zero rotation axis");
  } else if (n.has("translate")) {
    s.kind = TransformStep::Kind::translate;
    s.value = glm::dvec4(n.at("translate").vec<3>(-kInf, kInf, "(x, y, z)"), 0);
  } else {
    s.kind = TransformStep::Kind::scale;
    const glm::dvec3 k = n.at("scale").vec<3>(-kInf, kInf, "(sx, sy, sz)");
    if (k.x == 0 || k.y == 0 || k.z == 0) n.at("scale").fail("three non-zero scale factors");
    s.value = glm::dvec4(k, 0);
  }
  return s;
}

// nlohmann reports a syntax error with a byte offset: say the line and column instead.
std::string line_and_column(const std::string& text, std::size_t byte) {
  std::size_t line = 1, col = 1;
  for (std::size_t i = 0; i < byte && i < text.size(); ++i) {
    if (text[i] == '\n') {
      ++line;
      col = 1;
    } else {
      ++col;
    }
  }
  return "line " + std::to_string(line) + ", column " + std::to_string(col);
}

// nlohmann keeps the last of two equal keys; the contract makes a key given twice an error.
// Its parser callback sees every key, container and value as they are read: a stack of the
// open containers (the keys seen in each object, the element count of each array) names the
// JSON path of a repeated key. The stack is shared by the copies (nlohmann keeps a copy of
// the callback): after the parser gives up on a number beyond a double, it still says where.
class DuplicateKeys {
 public:
  static constexpr long kMaxObjectsInAnArray = 10000;
  explicit DuplicateKeys(const std::string& file)
      : file_(&file), stack_(std::make_shared<std::vector<Container>>()), open_(*stack_) {}
  DuplicateKeys(const DuplicateKeys& o) : file_(o.file_), stack_(o.stack_), open_(*stack_) {}
  DuplicateKeys& operator=(const DuplicateKeys&) = delete;
  // The path of the value being read when the parser stopped: the innermost array's element
  // is one past those counted, since a number is counted only once it has been read.
  // (`ahead` 0: the innermost element has been counted already, as an array or object is
  // when it starts.)
  std::string reading_path(int ahead = 1) const {
    std::string p;
    for (std::size_t i = 0; i < open_.size(); ++i)
      p += open_[i].array
               ? "[" + std::to_string(open_[i].index + (i + 1 == open_.size() ? ahead : 0)) + "]"
               : (p.empty() ? "" : ".") + open_[i].key;
    return p.empty() ? "(top level)" : p;
  }
  bool operator()(int, Json::parse_event_t event, Json& parsed) {
    using E = Json::parse_event_t;
    switch (event) {
      case E::object_start:
      case E::array_start:
        count_element();
        // nlohmann's callback parser looks through the enclosing array at every object's end:
        // an array of n objects costs n^2 (a 16 MiB transform of 800k steps took 4 minutes).
        // No scene has near this many; refused here, before that cost.
        if (!open_.empty() && open_.back().array && open_.back().index >= kMaxObjectsInAnArray)
          throw InputError(*file_, reading_path(0),
                           "more than " + std::to_string(kMaxObjectsInAnArray) +
                               " elements in one array (meshlit's own limit)");
        open_.push_back({event == E::array_start, {}, {}, -1});
        break;
      case E::object_end:
      case E::array_end:
        open_.pop_back();
        break;
      case E::key: {
        Container& o = open_.back();
        std::string key = parsed.get<std::string>();
        if (!o.keys.insert(key).second)
          throw InputError(*file_, path(key),
                           "the key \"" + key + "\" is given twice (expected each key once)");
        o.key = std::move(key);
        break;
      }
      case E::value:
        count_element();
        break;
    }
    return true;
  }

 private:
  struct Container {
    bool array;
    std::unordered_set<std::string> keys;  // an object's keys so far (a hostile one has 1e5)
    std::string key;                // the key being read
    long index;                     // an array's element being read
  };
  void count_element() {
    if (!open_.empty() && open_.back().array) ++open_.back().index;
  }
  std::string path(const std::string& last) const {
    std::string p;
    for (std::size_t i = 0; i + 1 < open_.size(); ++i)
      p += open_[i].array ? "[" + std::to_string(open_[i].index) + "]"
                          : (p.empty() ? "" : ".") + open_[i].key;
    return p + (p.empty() ? "" : ".") + last;
  }
  const std::string* file_;
  std::shared_ptr<std::vector<Container>> stack_;
  std::vector<Container>& open_;
};

}  // namespace

namespace {

constexpr std::size_t kMaxSceneBytes = std::size_t(16) << 20;
constexpr int kMaxDepth = 32;  // the format nests 4 deep; this is far beyond any real scene

// Before parsing: a size and a nesting limit, so that no input exhausts memory or the stack
// (nlohmann's values destroy themselves recursively).
void check_shape(const std::string& text, const std::string& file) {
  if (text.size() > kMaxSceneBytes)
    throw InputError(file, "",
                     "a scene of " + std::to_string(text.size()) + " bytes is more than the " +
                         std::to_string(kMaxSceneBytes >> 20) + " MiB a scene may be");
  // A JSON text has no NUL byte (nlohmann stops reading at one, silently): most often this is
  // a binary file given as a scene.
  if (const std::size_t nul = text.find('\0'); nul != std::string::npos)
    throw InputError(file, line_and_column(text, nul),
                     "a NUL byte: not a JSON text (a binary file?)");
  int depth = 0;
  bool in_string = false, escaped = false;
  std::size_t line = 1;
  for (char c : text) {
    if (c == '\n') ++line;
    if (in_string) {
      if (escaped)
        escaped = false;
      else if (c == '\\')
        escaped = true;
      else if (c == '"')
        in_string = false;
      continue;
    }
    if (c == '"') in_string = true;
    if (c == '[' || c == '{') {
      if (++depth > kMaxDepth)
        throw InputError(file, "line " + std::to_string(line),
                         "nested deeper than " + std::to_string(kMaxDepth) + " levels");
    }
    if (c == ']' || c == '}') --depth;
  }
}

}  // namespace

Scene parse_scene(const std::string& text, const std::string& file) {
  check_shape(text, file);
  Json root;
  const DuplicateKeys keys(file);
  try {
    root = Json::parse(text, keys);
  } catch (const Json::parse_error& e) {
    std::string why = e.what();
    const std::size_t colon = why.rfind(": ");
    if (colon != std::string::npos) why = why.substr(colon + 2);
    throw InputError(file, line_and_column(text, e.byte ? e.byte - 1 : 0),
                     "not valid JSON: " + why);
  } catch (const Json::out_of_range&) {  // nlohmann's number overflow (e.g. 1e999)
    throw InputError(file, keys.reading_path(),
                     "a number is out of the range of a double (expected a finite number)");
  }
  const Node n(root, "", file);
  n.object({"mesh", "size", "background", "camera", "transform", "shading", "specular", "normals",
            "two_sided", "global_ambient", "lights", "material", "back_material"});
  Scene s;
  s.file = file;
  if (n.has("mesh")) {
    s.mesh = n.at("mesh").string();
    // open() would stop at a NUL: "evil\u0000.obj" would open "evil", past the extension check.
    if (s.mesh.find('\0') != std::string::npos) n.at("mesh").fail("a file path without a NUL");
  }
  if (n.has("size")) {
    const Node sz = n.at("size");
    sz.array(2, 2, "[width, height]");
    s.width = sz.at(std::size_t(0)).integer(1, 16384);
    s.height = sz.at(std::size_t(1)).integer(1, 16384);
  }
  if (n.has("background")) s.background = n.at("background").vec<3>(0, 1, "in [0, 1]");
  if (n.has("camera")) s.camera = parse_camera(n.at("camera"));
  if (n.has("transform")) {
    const Node t = n.at("transform");
    // The format sets no limit; the parse's own, 10000 objects in an array, bounds it.
    const std::size_t k = t.array(0, std::size_t(-1), "an array of transform steps");
    for (std::size_t i = 0; i < k; ++i) s.transform.push_back(parse_step(t.at(i)));
    // Each step is valid alone; their product may still leave double (two scales of 1e300)
    // or collapse (two of 1e-300): the normals need M's inverse.
    const glm::dmat4 m = model_matrix(s.transform);
    const glm::dmat3 linear(m);
    const double det = glm::determinant(linear);
    bool finite = std::isfinite(det) && det != 0;
    const glm::dmat3 inv = finite ? glm::inverse(linear) : glm::dmat3(0);
    for (int c = 0; c < 4 && finite; ++c)
      for (int r = 0; r < 4; ++r) finite = finite && std::isfinite(m[c][r]);
    for (int c = 0; c < 3 && finite; ++c)
      for (int r = 0; r < 3; ++r) finite = finite && std::isfinite(inv[c][r]);
    if (!finite)
      t.fail("steps whose product is an invertible matrix in double precision (these overflow "
             "or collapse it)");
  }
  if (n.has("shading"))
    s.shading = n.at("shading").choice<Shading>(
        {{"flat", Shading::flat}, {"gouraud", Shading::gouraud}, {"phong", Shading::phong}});
  if (n.has("specular"))
    s.specular = n.at("specular")
                     .choice<Highlight>({{"blinn", Highlight::blinn}, {"phong", Highlight::phong}});
  if (n.has("normals")) {
    const Node ns = n.at("normals");
    ns.object({"face", "vertex", "crease_angle"});
    if (ns.has("face"))
      s.normals.face = ns.at("face").choice<FaceNormalSource>(
          {{"newell", FaceNormalSource::newell}, {"cross", FaceNormalSource::cross}});
    if (ns.has("vertex"))
      s.normals.vertex =
          ns.at("vertex").choice<VertexNormalSource>({{"uniform", VertexNormalSource::uniform},
                                                      {"area", VertexNormalSource::area},
                                                      {"angle", VertexNormalSource::angle},
                                                      {"max", VertexNormalSource::max},
                                                      {"file", VertexNormalSource::file}});
    if (ns.has("crease_angle"))
      s.normals.crease_angle_degrees =
          ns.at("crease_angle").number(0, 180, "in [0, 180] (degrees)");
  }
  if (n.has("two_sided")) s.two_sided = n.at("two_sided").boolean();
  if (n.has("global_ambient")) s.global_ambient = light_colour(n.at("global_ambient"));
  if (n.has("lights")) {
    const Node ls = n.at("lights");
    const std::size_t k = ls.array(0, Scene::kMaxLights, "an array of at most 8 lights");
    s.lights.clear();
    for (std::size_t i = 0; i < k; ++i) s.lights.push_back(parse_light(ls.at(i)));
  }
  if (n.has("material")) s.material = parse_material(n.at("material"));
  if (n.has("back_material")) s.back_material = parse_material(n.at("back_material"));
  return s;
}

Scene read_scene_file(const std::string& path) {
  return parse_scene(read_file_bytes(path, kMaxSceneBytes), path);
}

namespace {

template <int N>
Json arr(const glm::vec<N, double>& v) {
  Json a = Json::array();
  for (int i = 0; i < N; ++i) a.push_back(v[i]);
  return a;
}

Json material_json(const MaterialOverrides& m) {
  Json j = Json::object();
  if (m.ambient) j["ambient"] = arr(*m.ambient);
  if (m.diffuse) j["diffuse"] = arr(*m.diffuse);
  if (m.specular) j["specular"] = arr(*m.specular);
  if (m.emissive) j["emissive"] = arr(*m.emissive);
  if (m.shininess) j["shininess"] = *m.shininess;
  return j;
}

const char* name(Shading s) {
  return s == Shading::flat ? "flat" : s == Shading::gouraud ? "gouraud" : "phong";
}
const char* name(LightFrame f) {
  return f == LightFrame::camera ? "camera" : f == LightFrame::world ? "world" : "object";
}
const char* name(VertexNormalSource v) {
  switch (v) {
    case VertexNormalSource::uniform:
      return "uniform";
    case VertexNormalSource::area:
      return "area";
    case VertexNormalSource::angle:
      return "angle";
    case VertexNormalSource::max:
      return "max";
    case VertexNormalSource::file:
      return "file";
  }
  return "uniform";
}

}  // namespace

std::string scene_to_json(const Scene& s) {
  Json j;
  if (!s.mesh.empty()) j["mesh"] = s.mesh;
  j["size"] = {s.width, s.height};
  j["background"] = arr(s.background);
  Json cam = Json::object();
  if (s.camera.position) cam["position"] = arr(*s.camera.position);
  if (s.camera.focal_point) cam["focal_point"] = arr(*s.camera.focal_point);
  if (s.camera.view_up) cam["view_up"] = arr(*s.camera.view_up);
  cam["view_angle"] = s.camera.view_angle_degrees;
  cam["view"] = to_string(s.camera.view);
  cam["azimuth"] = s.camera.azimuth_degrees;
  cam["elevation"] = s.camera.elevation_degrees;
  cam["zoom"] = s.camera.zoom;
  if (s.camera.clipping_range)
    cam["clipping_range"] = {(*s.camera.clipping_range)[0], (*s.camera.clipping_range)[1]};
  j["camera"] = cam;
  Json steps = Json::array();
  for (const TransformStep& t : s.transform) {
    if (t.kind == TransformStep::Kind::rotate) steps.push_back({{"rotate", arr(t.value)}});
    if (t.kind == TransformStep::Kind::translate)
      steps.push_back({{"translate", arr(glm::dvec3(t.value))}});
    if (t.kind == TransformStep::Kind::scale)
      steps.push_back({{"scale", arr(glm::dvec3(t.value))}});
  }
  j["transform"] = steps;
  j["shading"] = name(s.shading);
  j["specular"] = s.specular == Highlight::blinn ? "blinn" : "phong";
  j["normals"] = {{"face", s.normals.face == FaceNormalSource::newell ? "newell" : "cross"},
                  {"vertex", name(s.normals.vertex)},
                  {"crease_angle", s.normals.crease_angle_degrees}};
  j["two_sided"] = s.two_sided;
  j["global_ambient"] = arr(s.global_ambient);
  Json lights = Json::array();
  for (const Light& l : s.lights) {
    Json lj = {{"position", arr(l.position)}, {"frame", name(l.frame)},
               {"ambient", arr(l.ambient)},   {"diffuse", arr(l.diffuse)},
               {"specular", arr(l.specular)}, {"attenuation", arr(l.attenuation)}};
    if (l.spot)
      lj["spot"] = {{"direction", arr(l.spot->direction)},
                    {"cutoff", l.spot->cutoff_degrees},
                    {"exponent", l.spot->exponent}};
    lights.push_back(lj);
  }
  j["lights"] = lights;
  if (!s.material.empty()) j["material"] = material_json(s.material);
  if (!s.back_material.empty()) j["back_material"] = material_json(s.back_material);
  return j.dump(2) + "\n";
}

}  // namespace meshlit
