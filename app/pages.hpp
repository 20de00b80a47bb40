// How a one-shot render process takes memory from glibc's malloc (docs/performance.md,
// "Pages"). Most of a shot's memory is touched once: the file's bytes, the connectivity's
// scratch, VTK's arrays, the driver's buffers and framebuffers. Each fresh 4 KiB page costs a
// trap, an allocation and a clear in the kernel, and at 1M faces those faults were the largest
// single cost of the process. These calls change only where memory comes from, never what is
// computed: the images are the same bytes with or without them.
#pragma once

#include <cstddef>
#include <string>

// AddressSanitizer's malloc is not glibc's: under it reserve_huge_page_heap reserves nothing.
#if defined(__SANITIZE_ADDRESS__)
#define MESHLIT_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define MESHLIT_ASAN 1
#endif
#endif

namespace meshlit {

// Freed memory stays in the process for the next allocation (glibc's mmap threshold at its
// largest, trimming off), so a stage reuses the pages the stage before it gave back.
void keep_freed_memory();

// What reserve_huge_page_heap did.
enum class HugePageHeap {
  reserved,    // `bytes` of heap, marked MADV_HUGEPAGE, are free for the next allocations
  turned_off,  // `setting` was "0": nothing changed
  too_few_free,  // the kernel had less than `min_free_bytes` free in 2 MiB blocks (or
                 // /proc/buddyinfo could not be read): nothing changed
  refused,     // the heap could not grow by `bytes`, the kernel has no transparent huge pages
               // (madvise said EINVAL), or the build is under AddressSanitizer: nothing
               // changed beyond keep_freed_memory's
};

// "reserved", "turned_off", "too_few_free" or "refused" (meshlit-shot --stats: huge_pages).
const char* name(HugePageHeap h);

// The bytes the kernel has free in blocks of `huge_bytes` or more, from the text of
// /proc/buddyinfo (per zone, the count of free blocks of 2^k pages of `page_bytes`, k = 0, 1,
// ...). 0 for text that is not in that form.
std::size_t free_bytes_in_huge_blocks(const std::string& buddyinfo, std::size_t page_bytes,
                                      std::size_t huge_bytes);

// Grows the main heap by `bytes` at once (virtual address space only: no page is touched),
// marks it for transparent huge pages, and frees it back into malloc, with malloc's own
// mappings turned off, so that every later allocation of the calling thread, big or small,
// comes from that range and faults in 2 MiB at a time. Calls keep_freed_memory first.
// `setting` is the value of MESHLIT_HUGE_PAGES (nullptr when unset): "0" turns this off;
// anything else, or unset, leaves it on.
//
// Only where the kernel already has `min_free_bytes` free in 2 MiB blocks: with its default
// `defrag=madvise`, a fault in a marked range that finds no free huge page compacts memory to
// make one, and on a machine whose free memory is fragmented that costs more than the 4 KiB
// faults it replaces. The count is taken once, here; the free blocks can still run out later.
// Resident memory grows by at most about one 2 MiB page per region in use. Memory beyond
// `bytes` comes from ordinary pages. For one process at its start, before the large
// allocations; not for a long-lived program (the heap is never given back).
HugePageHeap reserve_huge_page_heap(std::size_t bytes, const char* setting,
                                    std::size_t min_free_bytes);

}  // namespace meshlit
