// meshlit-normals IN -o OUT: recompute a mesh's normals and write it with them.

#include <cstdio>

#include "app/tool_main.hpp"
#include "meshio/normals.hpp"
#include "meshio/orient.hpp"
#include "meshio/read.hpp"
#include "meshio/write.hpp"

using namespace meshlit;

int main(int argc, char** argv) {
  CLI::App app{
      "Computes face and vertex normals and writes the mesh with them.\n"
      "OBJ: positions %.17g, vn to 9 digits, f v//vn per corner. PLY: binary, nx ny nz\n"
      "per vertex, crease vertices split (extra copies after the file's vertices).\n"
      "The file's vertices and faces are kept, in its order, even where the loader had to\n"
      "copy vertices for OpenMesh. Exit codes: 0 ok, 2 usage, 3 bad input, 1 the output\n"
      "cannot be written.",
      "meshlit-normals"};
  std::string in, out, face = "newell", vertex = "uniform";
  double crease = 180;
  bool orient = false;
  app.add_option("IN", in, "input mesh (.obj .off .ply .stl .om .vtp .vtk)")->required();
  app.add_option("-o,--output", out, "output mesh (.obj .ply .off .stl .om)")->required();
  app.add_option("--face-normals", face, "newell | cross")
      ->check(CLI::IsMember({"newell", "cross"}))
      ->capture_default_str();
  app.add_option("--vertex-normals", vertex, "uniform | area | angle | max")
      ->check(CLI::IsMember({"uniform", "area", "angle", "max"}))
      ->capture_default_str();
  app.add_option("--crease", crease, "crease angle in degrees, 0..180 (180: no creases)")
      ->check(finite_range(0, 180))
      ->capture_default_str();
  app.add_flag("--orient", orient,
               "wind every component coherently before the normals (closed ones outward; "
               "docs/inspection.md)");
  return tool_main(app, argc, argv, [&] {
    NormalOptions o;
    parse(face, o.face);
    parse(vertex, o.weighting);
    o.crease_angle_degrees = crease;
    LoadedMesh m = read_mesh_file(in);
    if (orient) orient_mesh(m);
    const FaceTable t = face_table(m, crease < 180);
    Normals<double> n;
    compute_normals(t, o, n);
    write_mesh_file(out, m, t, &n);
    for (const std::string& s : m.report.messages)
      std::fprintf(stderr, "meshlit-normals: %s: %s\n", in.c_str(), s.c_str());
    return kExitOk;
  });
}
