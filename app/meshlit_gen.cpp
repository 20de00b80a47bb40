// meshlit-gen SURFACE -o OUT: surfaces with exact normals, and the sample meshes of data/.

#include <cstdio>

#include "app/tool_main.hpp"
#include "meshio/generators.hpp"
#include "meshio/normals.hpp"
#include "meshio/read.hpp"
#include "meshio/write.hpp"

using namespace meshlit;

int main(int argc, char** argv) {
  CLI::App app{
      "Writes a generated mesh. Surfaces with exact normals (written as the file's\n"
      "normals in .obj and .ply): sphere, ellipsoid (icospheres, --resolution = level),\n"
      "torus, uvsphere (--resolution = cells around). Samples: cube, quadtorus,\n"
      "heightfield, teapot (--resolution = divisions per patch).\n"
      "Exit codes: 0 ok, 2 usage, 1 the output cannot be written.",
      "meshlit-gen"};
  std::string kind, out;
  int resolution = -1;
  bool irregular = false;
  std::uint32_t seed = 1;
  app.add_option("SURFACE", kind, "what to generate")
      ->required()
      ->check(CLI::IsMember({"sphere", "ellipsoid", "torus", "uvsphere", "cube", "quadtorus",
                             "heightfield", "teapot"}));
  app.add_option("-o,--output", out, "output mesh (.obj .ply .off .stl .om)")->required();
  app.add_option("--resolution", resolution,
                 "level, cells around, or divisions (default: 3, 32, 6)");
  app.add_flag("--irregular", irregular, "jittered vertices and mixed triangle sizes");
  app.add_option("--seed", seed, "random seed for --irregular")->capture_default_str();
  return tool_main(app, argc, argv, [&] {
    Surface s;
    if (parse(kind, s)) {
      SurfaceOptions o;
      o.surface = s;
      o.resolution = resolution >= 0                                     ? resolution
                     : (s == Surface::sphere || s == Surface::ellipsoid) ? 3
                                                                         : 32;
      o.irregular = irregular;
      o.seed = seed;
      ExactSurface e;
      try {
        e = make_surface(o);
      } catch (const std::invalid_argument& err) {
        std::fprintf(stderr, "meshlit-gen: %s\n", err.what());
        return int(kExitUsage);
      }
      const LoadedMesh m = as_loaded(std::move(e.mesh), kind);
      const FaceTable t = face_table(m.mesh);
      Normals<double> n;
      compute_face_normals<double>(t, FaceNormalMethod::newell, n.face);
      n.vertex = e.normals;
      write_mesh_file(out, m, t, &n);
      return int(kExitOk);
    }
    LoadedMesh m;
    if (kind == "cube") m = as_loaded(make_cube(), kind);
    if (kind == "quadtorus") m = as_loaded(make_quad_torus(resolution > 0 ? resolution : 24), kind);
    if (kind == "heightfield")
      m = as_loaded(make_height_field(resolution > 0 ? resolution : 16), kind);
    if (kind == "teapot") m = teapot_mesh(resolution > 0 ? resolution : 6);
    const FaceTable t = face_table(m.mesh);
    write_mesh_file(out, m, t, nullptr);
    return int(kExitOk);
  });
}
