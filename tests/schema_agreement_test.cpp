// docs/scene.schema.json and the scene reader agree, black-box: the schema is walked as data,
// and the reader is only asked to read scenes.
//
// For every object the schema describes (top level, camera, normals, a transform step, a light,
// its spot, material, back_material), a scene with an unknown key there must fail with the
// reader's "unknown key (expected one of: ...)", and that list must be the schema's properties
// there, as a set. Every `default` and `examples` value in the schema, put alone into a scene at
// its place, must read without error.

#include <cctype>
#include <fstream>
#include <ostream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "lighting/scene_json.hpp"
#include "meshio/errors.hpp"

using Json = nlohmann::json;
using meshlit::InputError;

namespace {

// The schema, or null when it cannot be read (the first test says why).
const Json& schema() {
  static const Json s = [] {
    std::ifstream in(MESHLIT_SCENE_SCHEMA);
    if (!in) return Json();
    return Json::parse(in, nullptr, /*allow_exceptions=*/false);
  }();
  return s;
}

// A place in a scene: keys, and element 0 of arrays ("" stands for [0]).
using Path = std::vector<std::string>;

std::string json_path(const Path& path) {
  std::string s;
  for (const std::string& step : path)
    s += step.empty() ? "[0]" : (s.empty() ? "" : ".") + step;
  return s;
}

std::string json_path(const Path& path, const std::string& key) {
  const std::string p = json_path(path);
  return p.empty() ? key : p + "." + key;
}

// "lights[0].spot" -> "lights0Spot": a test name of letters and digits only.
std::string camel(const std::string& text) {
  std::string out;
  bool upper = false;
  for (char c : text) {
    if (std::isalnum(static_cast<unsigned char>(c))) {
      out += upper ? char(std::toupper(static_cast<unsigned char>(c))) : c;
      upper = false;
    } else {
      upper = !out.empty();
    }
  }
  return out;
}

// `node` with local "$ref"s followed; the referring node's own keywords win.
Json resolved(Json node) {
  for (int guard = 0; node.is_object() && node.contains("$ref") && guard < 16; ++guard) {
    const std::string ref = node["$ref"].get<std::string>();
    if (ref.rfind("#/", 0) != 0) break;  // only local references are followed
    Json target = schema().at(Json::json_pointer(ref.substr(1)));
    node.erase("$ref");
    target.update(node);
    node = target;
  }
  return node;
}

// One object of the schema, where it sits in a scene, and its properties (the union over
// "oneOf" branches: a transform step is one of three one-key objects).
struct Place {
  Path path;
  std::map<std::string, Json> properties;
  bool closed = true;  // every branch has additionalProperties: false
  std::string name() const { return path.empty() ? "topLevel" : camel(json_path(path)); }
};

void PrintTo(const Place& p, std::ostream* os) {
  *os << "'" << json_path(p.path) << "'";
}

void walk(const Json& node, const Path& path, std::vector<Place>& out) {
  const Json n = resolved(node);
  if (!n.is_object()) return;
  std::vector<Json> branches;
  if (n.contains("oneOf"))
    for (const Json& b : n["oneOf"]) branches.push_back(resolved(b));
  if (n.contains("properties")) branches.push_back(n);
  Place place{path, {}, true};
  for (const Json& b : branches) {
    if (!b.contains("properties")) continue;
    place.closed = place.closed && b.value("additionalProperties", Json(true)) == Json(false);
    for (auto it = b["properties"].begin(); it != b["properties"].end(); ++it)
      place.properties[it.key()] = resolved(it.value());
  }
  if (!place.properties.empty()) {
    out.push_back(place);
    for (const auto& [key, sub] : place.properties) {
      Path child = path;
      child.push_back(key);
      walk(sub, child, out);
    }
  }
  if (n.contains("items") && n["items"].is_object()) {
    Path child = path;
    child.push_back("");
    walk(n["items"], child, out);
  }
}

std::vector<Place> places() {
  std::vector<Place> out;
  if (schema().is_object()) walk(schema(), {}, out);
  return out;
}

// The smallest scene holding `value` under `key` at `path`.
std::string scene_with(const Path& path, const std::string& key, const Json& value) {
  Json inner = Json::object();
  inner[key] = value;
  for (auto step = path.rbegin(); step != path.rend(); ++step) {
    if (step->empty()) {
      inner = Json::array({inner});
    } else {
      Json outer = Json::object();
      outer[*step] = inner;
      inner = outer;
    }
  }
  return inner.dump();
}

std::set<std::string> split_keys(const std::string& list) {
  std::set<std::string> keys;
  std::stringstream in(list);
  std::string key;
  while (std::getline(in, key, ',')) {
    const auto first = key.find_first_not_of(' ');
    keys.insert(first == std::string::npos ? "" : key.substr(first));
  }
  return keys;
}

std::string listed(const std::set<std::string>& keys) {
  std::string s;
  for (const std::string& k : keys) s += (s.empty() ? "" : ", ") + k;
  return s.empty() ? "(none)" : s;
}

}  // namespace

// The walk is not vacuous: the schema reads, and it describes every object of the format,
// each closed to unknown keys.
TEST(SchemaAgreement, schemaDescribesEveryObjectOfTheFormatClosed) {
  ASSERT_TRUE(schema().is_object()) << MESHLIT_SCENE_SCHEMA << " is missing or not JSON";
  std::set<std::string> found;
  for (const Place& p : places()) {
    found.insert(json_path(p.path));
    EXPECT_TRUE(p.closed) << "'" << json_path(p.path)
                          << "' does not have additionalProperties: false";
  }
  const std::set<std::string> expected = {"",          "camera",   "normals",       "transform[0]",
                                          "lights[0]", "lights[0].spot", "material", "back_material"};
  EXPECT_EQ(found, expected) << "objects found in the schema: " << listed(found);
}

class SchemaAgreesOnKeys : public ::testing::TestWithParam<Place> {};

TEST_P(SchemaAgreesOnKeys, unknownKeyErrorListsExactlyTheSchemasProperties) {
  const Place& p = GetParam();
  const std::string unknown = "zz_not_a_key";
  const std::string text = scene_with(p.path, unknown, 1);
  std::set<std::string> in_schema;
  for (const auto& kv : p.properties) in_schema.insert(kv.first);
  try {
    meshlit::parse_scene(text, "agree.json");
    FAIL() << "the reader accepted an unknown key: " << text;
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "agree.json");
    EXPECT_EQ(e.place(), json_path(p.path, unknown)) << e.what();
    const std::string prefix = "unknown key (expected one of: ";
    ASSERT_EQ(e.cause().rfind(prefix, 0), 0u) << e.what();
    ASSERT_EQ(e.cause().back(), ')') << e.what();
    const std::set<std::string> in_reader =
        split_keys(e.cause().substr(prefix.size(), e.cause().size() - prefix.size() - 1));
    std::set<std::string> only_reader, only_schema;
    for (const std::string& k : in_reader)
      if (!in_schema.count(k)) only_reader.insert(k);
    for (const std::string& k : in_schema)
      if (!in_reader.count(k)) only_schema.insert(k);
    EXPECT_TRUE(only_reader.empty() && only_schema.empty())
        << "at '" << json_path(p.path) << "': only the reader allows " << listed(only_reader)
        << "; only the schema has " << listed(only_schema) << " (" << e.what() << ")";
  }
}

INSTANTIATE_TEST_SUITE_P(Schema, SchemaAgreesOnKeys, ::testing::ValuesIn(places()),
                         [](const ::testing::TestParamInfo<Place>& i) { return i.param.name(); });

// One `default` or `examples` value of the schema, and the scene that holds it alone.
struct Value {
  std::string name, where, scene;
};

void PrintTo(const Value& v, std::ostream* os) {
  *os << v.scene;
}

std::vector<Value> values() {
  std::vector<Value> out;
  for (const Place& p : places()) {
    for (const auto& [key, sub] : p.properties) {
      const std::string base = camel(json_path(p.path, key));
      if (sub.contains("default"))
        out.push_back({base + "Default", json_path(p.path, key), scene_with(p.path, key, sub["default"])});
      if (sub.contains("examples") && sub["examples"].is_array()) {
        int k = 0;
        for (const Json& v : sub["examples"])
          out.push_back({base + "Example" + std::to_string(++k), json_path(p.path, key),
                         scene_with(p.path, key, v)});
      }
    }
  }
  return out;
}

class SchemaAgreesOnValues : public ::testing::TestWithParam<Value> {};

TEST_P(SchemaAgreesOnValues, readerReadsTheSchemasDefaultOrExample) {
  const Value& v = GetParam();
  try {
    meshlit::parse_scene(v.scene, "agree.json");
  } catch (const InputError& e) {
    ADD_FAILURE() << "the schema's value for '" << v.where << "' is refused: " << v.scene
                  << " -> " << e.what();
  }
}

INSTANTIATE_TEST_SUITE_P(Schema, SchemaAgreesOnValues, ::testing::ValuesIn(values()),
                         [](const ::testing::TestParamInfo<Value>& i) { return i.param.name; });
