#include "app/pages.hpp"

#include <malloc.h>
#include <sys/mman.h>

#include <climits>
#include <cstdint>
#include <cstdlib>
#include <cstring>

namespace meshlit {

void keep_freed_memory() {
  mallopt(M_MMAP_THRESHOLD, 32 << 20);  // glibc's largest
  mallopt(M_TRIM_THRESHOLD, INT_MAX);
}

HugePageHeap reserve_huge_page_heap(std::size_t bytes, const char* setting) {
  keep_freed_memory();
  if (setting && std::strcmp(setting, "0") == 0) return HugePageHeap::turned_off;
#if defined(MESHLIT_ASAN)
  // AddressSanitizer's malloc is not glibc's: the block would be a mapping of its own, and
  // freeing it would poison its shadow (bytes / 8) for nothing.
  (void)bytes;
  return HugePageHeap::refused;
#else
  // With mmap off, a block of any size comes from the heap, so this one extends it by `bytes`
  // and, freed, becomes the heap's top, which trimming off keeps.
  mallopt(M_MMAP_MAX, 0);
  void* block = std::malloc(bytes);
  if (!block) {
    mallopt(M_MMAP_MAX, 65536);  // glibc's default
    return HugePageHeap::refused;
  }
  const std::uintptr_t huge = std::uintptr_t(2) << 20;
  const std::uintptr_t begin = (reinterpret_cast<std::uintptr_t>(block) + huge - 1) & ~(huge - 1);
  const std::uintptr_t end = (reinterpret_cast<std::uintptr_t>(block) + bytes) & ~(huge - 1);
  const bool marked =
      end > begin && madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE) == 0;
  std::free(block);
  if (!marked) {
    mallopt(M_MMAP_MAX, 65536);
    return HugePageHeap::refused;
  }
  return HugePageHeap::reserved;
#endif
}

}  // namespace meshlit
