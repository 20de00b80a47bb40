#pragma once
// Internal to vtk_check_legacy.cpp and vtk_check_vtp.cpp: what both checks share.

#include <cctype>
#include <cstdint>
#include <cstring>
#include <string>

#include "meshio/errors.hpp"

namespace meshlit::detail::vtk_check {

using u128 = unsigned __int128;

inline std::string lower(std::string s) {
  for (char& c : s) c = char(std::tolower(static_cast<unsigned char>(c)));
  return s;
}
inline bool starts(const std::string& s, const char* prefix) {
  return s.compare(0, std::strlen(prefix), prefix) == 0;
}

// Memory: VTK's arrays (at most 8 bytes a value, held twice while they are converted), the
// mesh meshlit builds (about 120 bytes a vertex and 400 a face, builder.cpp) and, for XML, the
// element tree VTK's parser keeps: 2.4 to 2.8 KB an element measured (vtkXMLDataElement),
// even for "<a/>", so that 100000 one-array pieces (10 MB) take 800 MB in VTK.
inline void check_memory(const std::string& path, u128 values, u128 points, u128 faces,
                         u128 xml_elements = 0) {
  const u128 need = 16 * values + 120 * points + 400 * faces + 4096 * xml_elements;
  const std::size_t have = available_memory();
  if (have > 0 && need > u128(0.8 * double(have)))
    throw InputError(path, "",
                     "reading its " + std::to_string(std::uint64_t(points)) + " points" +
                         (xml_elements ? ", " : " and ") + std::to_string(std::uint64_t(faces)) +
                         " cells" +
                         (xml_elements ? " and " + std::to_string(std::uint64_t(xml_elements)) +
                                             " XML elements"
                                       : std::string()) +
                         " needs about " +
                         std::to_string(std::uint64_t(need >> 20)) + " MiB; " +
                         std::to_string(have >> 20) + " MiB are available");
}

}  // namespace meshlit::detail::vtk_check
