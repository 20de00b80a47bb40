#include "meshio/errors.hpp"

#include <cstdio>

namespace meshlit {

std::string printable(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (const char ch : text) {
    const auto c = static_cast<unsigned char>(ch);
    if (c < 0x20 || c == 0x7f) {
      char hex[5];
      std::snprintf(hex, sizeof hex, "\\x%02x", c);
      out += hex;
    } else {
      out += ch;
    }
  }
  return out;
}

InputError::InputError(std::string file, std::string place, std::string cause)
    : std::runtime_error(printable(file) + (place.empty() ? "" : ":" + printable(place)) + ": " +
                         printable(cause)),
      file_(std::move(file)),
      place_(std::move(place)),
      cause_(std::move(cause)) {}

std::size_t available_memory() {
  std::FILE* f = std::fopen("/proc/meminfo", "r");
  if (!f) return 0;
  char line[256];
  std::size_t kb = 0;
  while (std::fgets(line, sizeof line, f))
    if (std::sscanf(line, "MemAvailable: %zu kB", &kb) == 1) break;
  std::fclose(f);
  return kb * 1024;
}

}  // namespace meshlit
