#include "meshio/errors.hpp"

#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <string>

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

namespace {

std::size_t meminfo_available() {
  std::FILE* f = std::fopen("/proc/meminfo", "r");
  if (!f) return 0;
  char line[256];
  std::size_t kb = 0;
  while (std::fgets(line, sizeof line, f))
    if (std::sscanf(line, "MemAvailable: %zu kB", &kb) == 1) break;
  std::fclose(f);
  return kb * 1024;
}

// What RLIMIT_AS (ulimit -v) leaves of this process's address space; SIZE_MAX when unlimited.
std::size_t address_space_left() {
  rlimit r{};
  if (::getrlimit(RLIMIT_AS, &r) != 0 || r.rlim_cur == RLIM_INFINITY) return SIZE_MAX;
  std::FILE* f = std::fopen("/proc/self/statm", "r");
  unsigned long long pages = 0;
  const bool read = f && std::fscanf(f, "%llu", &pages) == 1;
  if (f) std::fclose(f);
  if (!read) return SIZE_MAX;
  const unsigned long long used = pages * static_cast<unsigned long long>(::sysconf(_SC_PAGESIZE));
  return used >= r.rlim_cur ? 0 : std::size_t(r.rlim_cur - used);
}

}  // namespace

// What the cgroup (v2) this process is in leaves below its memory.max, its page cache counted
// as free; SIZE_MAX when there is no such limit (containers and systemd units set one that
// MemAvailable does not show). A cgroup v1 limit, or a parent's, is not read.
std::size_t cgroup_memory_left(const std::string& proc_cgroup, const std::string& sys_cgroup) {
  std::FILE* f = std::fopen(proc_cgroup.c_str(), "r");
  if (!f) return SIZE_MAX;
  char line[4096];
  std::string path;
  while (std::fgets(line, sizeof line, f))
    if (std::strncmp(line, "0::", 3) == 0) {
      path = line + 3;
      while (!path.empty() && (path.back() == '\n' || path.back() == '\r')) path.pop_back();
      break;
    }
  std::fclose(f);
  if (path.empty()) return SIZE_MAX;
  auto number = [](const std::string& file, unsigned long long& v) {
    std::FILE* g = std::fopen(file.c_str(), "r");
    if (!g) return false;
    const bool ok = std::fscanf(g, "%llu", &v) == 1;  // "max" reads as no number: no limit
    std::fclose(g);
    return ok;
  };
  unsigned long long max = 0, current = 0;
  const std::string dir = sys_cgroup + path;
  if (!number(dir + "/memory.max", max) || !number(dir + "/memory.current", current))
    return SIZE_MAX;
  // memory.current counts the page cache, which the kernel gives back under the limit: after
  // a build it can be most of the limit. What is in use is the rest (memory.stat's "file").
  if (std::FILE* stat = std::fopen((dir + "/memory.stat").c_str(), "r")) {
    char line[256];
    unsigned long long file = 0;
    while (std::fgets(line, sizeof line, stat))
      if (std::sscanf(line, "file %llu", &file) == 1) break;
    std::fclose(stat);
    current -= std::min(file, current);
  }
  return current >= max ? 0 : std::size_t(max - current);
}

std::size_t available_memory() {
  const std::size_t machine = meminfo_available();
  const std::size_t limit =
      std::min(address_space_left(), cgroup_memory_left("/proc/self/cgroup", "/sys/fs/cgroup"));
  if (limit == SIZE_MAX) return machine;
  // At least 1: 0 means "unknown" to the callers, who would then not refuse anything.
  return std::max<std::size_t>(1, machine == 0 ? limit : std::min(machine, limit));
}

}  // namespace meshlit
