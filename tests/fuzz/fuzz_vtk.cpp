// libFuzzer target: VTK polydata bytes through meshlit's structural checks (meshio/
// vtk_check_legacy.cpp, vtk_check_vtp.cpp) and, when they pass, VTK 9.1's reader and MeshBuilder,
// as read_mesh_file reads them. MESHLIT_FUZZ_XML is 1 for .vtp (XML), 0 for legacy .vtk. Whatever
// passes the checks must not crash VTK: bad input ends in an InputError, never a crash, a hang or a
// sanitizer report (VTK is not instrumented, but its reads and writes of meshlit's memory are still
// checked by ASan's interceptors and its allocations by the RSS limit).

#include <cstddef>
#include <cstdint>
#include <string>

#include "meshio/builder.hpp"
#include "meshio/errors.hpp"
#include "meshio/omerr_capture.hpp"
#include "meshio/vtk_check.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  meshlit::LoadedMesh out;
  meshlit::detail::MeshBuilder b(out, MESHLIT_FUZZ_XML ? "fuzz.vtp" : "fuzz.vtk");
  meshlit::detail::OmerrCapture quiet;
  try {
    meshlit::detail::read_vtk_bytes(bytes, MESHLIT_FUZZ_XML, b);
    b.finish();
  } catch (const meshlit::InputError&) {
  }
  return 0;
}
