// .om files: OpenMesh's format, read by meshlit's own reader (om_format.cpp), from the bytes
// read_file_bytes gives (so that only a regular file's bytes ever reach a parser).

#include "meshio/builder.hpp"
#include "meshio/mesh.hpp"
#include "meshio/om_format.hpp"
#include "meshio/omerr_capture.hpp"
#include "meshio/read.hpp"

namespace meshlit::detail {

void read_om(const std::string& path, LoadedMesh& out) {
  const std::string bytes = read_file_bytes(path);
  MeshBuilder b(out, path);
  OmerrCapture quiet;  // OpenMesh prints a line for every face it refuses; the report says it
  read_om_bytes(bytes, b);
}

}  // namespace meshlit::detail
