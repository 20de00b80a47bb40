#include "app/pages.hpp"

#include <malloc.h>
#include <sys/mman.h>
#include <unistd.h>

#include <climits>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>

namespace meshlit {

namespace {
constexpr std::size_t kHugePage = std::size_t(2) << 20;  // x86-64's transparent huge page
}

void keep_freed_memory() {
  mallopt(M_MMAP_THRESHOLD, 32 << 20);  // glibc's largest
  mallopt(M_TRIM_THRESHOLD, INT_MAX);
}

const char* name(HugePageHeap h) {
  switch (h) {
    case HugePageHeap::reserved: return "reserved";
    case HugePageHeap::turned_off: return "turned_off";
    case HugePageHeap::too_few_free: return "too_few_free";
    case HugePageHeap::refused: return "refused";
  }
  return "?";
}

std::size_t free_bytes_in_huge_blocks(const std::string& buddyinfo, std::size_t page_bytes,
                                      std::size_t huge_bytes) {
  std::size_t total = 0;
  std::istringstream lines(buddyinfo);
  for (std::string line; std::getline(lines, line);) {
    // "Node 0, zone   Normal   4618   4806 ...": the counts follow the zone's name.
    const std::size_t zone = line.find("zone");
    if (line.rfind("Node", 0) != 0 || zone == std::string::npos) return 0;
    std::istringstream fields(line.substr(zone + 4));
    std::string zone_name;
    fields >> zone_name;
    std::size_t block = page_bytes;
    for (unsigned long long count; fields >> count; block *= 2)
      if (block >= huge_bytes) total += std::size_t(count) * block;
    if (!fields.eof()) return 0;
  }
  return total;
}

HugePageHeap reserve_huge_page_heap(std::size_t bytes, const char* setting,
                                    std::size_t min_free_bytes) {
  keep_freed_memory();
  if (setting && std::strcmp(setting, "0") == 0) return HugePageHeap::turned_off;
#if defined(MESHLIT_ASAN)
  // AddressSanitizer's malloc is not glibc's: the block would be a mapping of its own, and
  // freeing it would poison its shadow (bytes / 8) for nothing.
  (void)bytes;
  (void)min_free_bytes;
  return HugePageHeap::refused;
#else
  if (min_free_bytes > 0) {
    std::ifstream file("/proc/buddyinfo");
    std::ostringstream text;
    text << file.rdbuf();
    const long page = sysconf(_SC_PAGESIZE);
    if (!file || page <= 0 ||
        free_bytes_in_huge_blocks(text.str(), std::size_t(page), kHugePage) <
            min_free_bytes)
      return HugePageHeap::too_few_free;
  }
  // With mmap off, a block of any size comes from the heap, so this one extends it by `bytes`
  // and, freed, becomes the heap's top, which trimming off keeps.
  mallopt(M_MMAP_MAX, 0);
  bool marked = false;
  if (void* block = std::malloc(bytes)) {
    const std::uintptr_t at = reinterpret_cast<std::uintptr_t>(block), huge = kHugePage;
    const std::uintptr_t begin = (at + huge - 1) & ~(huge - 1), end = (at + bytes) & ~(huge - 1);
    marked = end > begin &&
             madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE) == 0;
    std::free(block);
  }
  if (!marked) {
    mallopt(M_MMAP_MAX, 65536);  // glibc's default
    return HugePageHeap::refused;
  }
  return HugePageHeap::reserved;
#endif
}

}  // namespace meshlit
