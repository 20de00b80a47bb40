// meshlit-info MESH: what a person inspecting a mesh wants to know, before looking at it.

#include <cstdio>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "app/tool_main.hpp"
#include "meshio/info.hpp"
#include "meshio/orient.hpp"
#include "meshio/read.hpp"

using namespace meshlit;

namespace {

std::string optional_number(const std::optional<double>& v) {
  if (!v) return "-";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.12g", *v);
  return buf;
}

nlohmann::json optional_json(const std::optional<double>& v) {
  return v ? nlohmann::json(*v) : nlohmann::json(nullptr);
}

void print_text(const LoadedMesh& m, const MeshInfo& i, bool components) {
  std::printf("mesh          %s (%s)\n", m.path.c_str(), m.format.c_str());
  std::printf("vertices      %zu\n", i.vertices);
  std::printf("faces         %zu  (", i.faces);
  bool first = true;
  for (auto [size, count] : i.polygon_sizes) {
    std::printf("%s%zu with %zu vertices", first ? "" : ", ", count, size);
    first = false;
  }
  std::printf(")\n");
  std::printf("edges         %zu\n", i.edges);
  std::printf("bounds        x [%.9g, %.9g]  y [%.9g, %.9g]  z [%.9g, %.9g]\n", i.bounds_min[0],
              i.bounds_max[0], i.bounds_min[1], i.bounds_max[1], i.bounds_min[2], i.bounds_max[2]);
  std::printf("boundary      %zu edges%s\n", i.boundary_edges, i.closed() ? " (closed)" : "");
  std::printf("non-manifold  %zu edges, %zu vertices\n", i.non_manifold_edges,
              i.non_manifold_vertices);
  if (i.winding_consistent())
    std::printf("winding       consistent\n");
  else
    std::printf("winding       inconsistent: %zu edges are traversed twice in the same direction\n",
                i.flipped_edges);
  std::printf("isolated      %zu vertices\n", i.isolated_vertices);
  if (i.degenerate_faces)
    std::printf("degenerate    %zu zero-area faces (first: face %lld)\n", i.degenerate_faces,
                i.first_degenerate_face);
  else
    std::printf("degenerate    0 zero-area faces\n");
  if (i.max_newell_cross_face >= 0)
    std::printf("newell/cross  max %.6g deg apart at face %lld; %zu faces over 1 deg\n",
                i.max_newell_cross_degrees, i.max_newell_cross_face, i.faces_over_1_degree);
  else
    std::printf("newell/cross  agree on every face\n");
  std::printf("components    %zu\n", i.components.size());
  std::printf("boundary      %zu loops\n", i.boundary_loops);
  std::printf("area          %.12g\n", i.area);
  if (i.volume)
    std::printf("volume        %.12g\n", *i.volume);
  else
    std::printf("volume        - (not closed and consistently wound)\n");
  std::printf("euler         %lld (V - E + F over the %zu vertices faces use)\n",
              i.euler_characteristic(), i.used_vertices);
  if (i.genus)
    std::printf("genus         %lld\n", *i.genus);
  else
    std::printf("genus         - (not closed, manifold and consistently wound)\n");
  if (components) {
    std::printf("  component  first face  faces  boundary loops  area  volume  closed  winding\n");
    for (std::size_t k = 0; k < i.components.size(); ++k) {
      const ComponentInfo& c = i.components[k];
      std::printf("  %zu  %zu  %zu  %zu  %.12g  %s  %s  %s\n", k, c.first_face, c.faces,
                  c.boundary_loops, c.area, optional_number(c.volume).c_str(),
                  c.closed() ? "closed" : "open",
                  c.winding_consistent() ? "consistent" : "inconsistent");
    }
  }
  const LoadReport& r = m.report;
  if (r.changed() || !r.messages.empty()) {
    std::printf(
        "loader        %zu faces dropped, %zu had a repeated vertex removed, %zu kept on "
        "%zu copied vertices\n",
        r.faces_dropped, r.faces_with_repeats_fixed, r.faces_split_off, r.vertices_duplicated);
  if (r.faces_flipped || r.orient_stopping_edges)
    std::printf("orient        %zu faces flipped in %zu components; %zu non-manifold edges stop it\n",
                r.faces_flipped, r.components_flipped, r.orient_stopping_edges);
  }
  for (const std::string& s : r.messages) std::printf("  %s\n", s.c_str());
  if (r.messages_suppressed) std::printf("  ... and %zu more\n", r.messages_suppressed);
}

nlohmann::json to_json(const LoadedMesh& m, const MeshInfo& i, bool components) {
  nlohmann::json sizes = nlohmann::json::object();
  for (auto [size, count] : i.polygon_sizes) sizes[std::to_string(size)] = count;
  const LoadReport& r = m.report;
  nlohmann::json out = {{"mesh", m.path},
          {"format", m.format},
          {"vertices", i.vertices},
          {"faces", i.faces},
          {"edges", i.edges},
          {"polygon_sizes", sizes},
          {"bounds",
           {{i.bounds_min[0], i.bounds_min[1], i.bounds_min[2]},
            {i.bounds_max[0], i.bounds_max[1], i.bounds_max[2]}}},
          {"boundary_edges", i.boundary_edges},
          {"closed", i.closed()},
          {"non_manifold_edges", i.non_manifold_edges},
          {"non_manifold_vertices", i.non_manifold_vertices},
          {"flipped_edges", i.flipped_edges},
          {"winding_consistent", i.winding_consistent()},
          {"isolated_vertices", i.isolated_vertices},
          {"degenerate_faces", i.degenerate_faces},
          {"first_degenerate_face", i.first_degenerate_face},
          {"max_newell_cross_degrees", i.max_newell_cross_degrees},
          {"max_newell_cross_face", i.max_newell_cross_face},
          {"faces_over_1_degree", i.faces_over_1_degree},
          {"components", i.components.size()},
          {"boundary_loops", i.boundary_loops},
          {"area", i.area},
          {"volume", optional_json(i.volume)},
          {"euler_characteristic", i.euler_characteristic()},
          {"genus", i.genus ? nlohmann::json(*i.genus) : nlohmann::json(nullptr)},
          {"loader",
           {{"faces_in_file", r.faces_in_file},
            {"faces_dropped", r.faces_dropped},
            {"faces_with_repeats_fixed", r.faces_with_repeats_fixed},
            {"faces_split_off", r.faces_split_off},
            {"vertices_duplicated", r.vertices_duplicated},
            {"faces_flipped", r.faces_flipped},
            {"components_flipped", r.components_flipped},
            {"orient_stopping_edges", r.orient_stopping_edges},
            {"messages", r.messages}}}};
  if (components) {
    nlohmann::json list = nlohmann::json::array();
    for (const ComponentInfo& c : i.components)
      list.push_back({{"first_face", c.first_face},
                      {"faces", c.faces},
                      {"vertices", c.vertices},
                      {"edges", c.edges},
                      {"boundary_edges", c.boundary_edges},
                      {"boundary_loops", c.boundary_loops},
                      {"non_manifold_edges", c.non_manifold_edges},
                      {"flipped_edges", c.flipped_edges},
                      {"area", c.area},
                      {"volume", optional_json(c.volume)},
                      {"euler_characteristic", c.euler_characteristic()},
                      {"closed", c.closed()},
                      {"winding_consistent", c.winding_consistent()}});
    out["component_list"] = list;
  }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "Prints what is in a mesh file: counts, polygon sizes, bounds, boundary,\n"
      "non-manifold parts, winding, degenerate faces and how far Newell and cross-product\n"
      "face normals disagree. Counted on the file's own vertices and faces (copies the loader\n"
      "makes for OpenMesh change nothing); closed means no boundary edge, whatever the\n"
      "winding. Measures: components, boundary loops, area, signed volume (closed and\n"
      "consistently wound only), Euler characteristic, genus (closed manifolds only);\n"
      "docs/inspection.md defines them. Reads .obj .off .ply .stl .om .vtp .vtk.\n"
      "Exit codes: 0 ok, 2 usage, 3 bad input.",
      "meshlit-info"};
  std::string path;
  bool json = false, components = false, orient = false;
  app.add_option("MESH", path, "mesh file")->required();
  app.add_flag("--json", json, "print one JSON object instead of text");
  app.add_flag("--components", components,
               "one row per component (in --json: \"component_list\")");
  app.add_flag("--orient", orient,
               "wind every component coherently first (closed ones outward; docs/inspection.md)");
  return tool_main(app, argc, argv, [&] {
    LoadedMesh m = read_mesh_file(path);
    if (orient) orient_mesh(m);
    const MeshInfo info = mesh_info(m);
    if (json)
      std::printf("%s\n", to_json(m, info, components).dump().c_str());
    else
      print_text(m, info, components);
    return kExitOk;
  });
}
