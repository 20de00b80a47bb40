// .om files, read by OpenMesh.

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>

#include <OpenMesh/Core/IO/MeshIO.hh>

#include "meshio/errors.hpp"
#include "meshio/mesh.hpp"
#include "meshio/omerr_capture.hpp"

namespace meshlit::detail {

void read_om(const std::string& path, LoadedMesh& out) {
  {
    std::FILE* f = std::fopen(path.c_str(), "rb");
    if (!f) throw InputError(path, "", std::string("cannot open: ") + std::strerror(errno));
    std::fclose(f);
  }
  OmerrCapture capture;
  if (!OpenMesh::IO::read_mesh(out.mesh, path)) {
    std::string why = capture.first_line();
    throw InputError(
        path, "",
        "OpenMesh could not read this OM file" + (why.empty() ? std::string() : " (" + why + ")"));
  }
  for (auto v : out.mesh.vertices()) {
    const Vec3d& p = out.mesh.point(v);
    if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2]))
      throw InputError(path, "vertex " + std::to_string(v.idx()),
                       "a coordinate is not a finite number");
  }
  out.file_vertex_count = out.mesh.n_vertices();
  out.file_vertex.resize(out.mesh.n_vertices());
  for (std::size_t i = 0; i < out.file_vertex.size(); ++i) out.file_vertex[i] = std::uint32_t(i);
  out.file_face.resize(out.mesh.n_faces());
  for (std::size_t i = 0; i < out.file_face.size(); ++i) out.file_face[i] = std::uint32_t(i);
  out.report.faces_in_file = out.mesh.n_faces();
  if (out.mesh.n_faces() == 0) throw InputError(path, "", "no faces: the mesh is empty");
}

}  // namespace meshlit::detail
