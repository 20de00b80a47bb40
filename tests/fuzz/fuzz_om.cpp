// libFuzzer target: meshlit's .om reader (meshio/om_format.cpp) on arbitrary bytes: the header,
// chunk and index checks, the halfedge cycle walks and MeshBuilder after them. Bad input must
// end in an InputError, never a crash, a hang, a sanitizer report or another exception.

#include <cstddef>
#include <cstdint>
#include <string>

#include "meshio/builder.hpp"
#include "meshio/errors.hpp"
#include "meshio/om_format.hpp"
#include "meshio/omerr_capture.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  meshlit::LoadedMesh out;
  meshlit::detail::MeshBuilder b(out, "fuzz.om");
  meshlit::detail::OmerrCapture quiet;
  try {
    meshlit::detail::read_om_bytes(bytes, b);
  } catch (const meshlit::InputError&) {
  }
  return 0;
}
