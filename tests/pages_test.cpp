// Where a shot's memory comes from (app/pages.hpp). Each case runs in a process of its own
// (ctest runs one case a process), as reserve_huge_page_heap changes malloc for the process.
// The cases that reserve ask for no free huge pages (min_free_bytes 0), so that they do not
// depend on the state of the machine's memory; too_few_free has its own case.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>

#include "app/pages.hpp"

using meshlit::HugePageHeap;
using meshlit::reserve_huge_page_heap;

// Two zones as /proc/buddyinfo lists them (4 KiB pages, blocks of 2^0 to 2^10 pages): the
// blocks of 2 MiB and up are DMA's 1 x 2 + 3 x 4 and Normal's 85 x 2 + 152 x 4 MiB.
TEST(FreeHugeBlocks, countsTheBlocksOfTwoMiBAndUp) {
  const std::string buddyinfo =
      "Node 0, zone      DMA      0      0      0      0      0      0"
      "      0      0      1      1      3 \n"
      "Node 0, zone   Normal   4618   4806   3312   2206   2179   1327"
      "   1162    535    201     85    152 \n";
  constexpr std::size_t M = std::size_t(1) << 20;
  EXPECT_EQ(meshlit::free_bytes_in_huge_blocks(buddyinfo, 4096, 2 * M), (2 + 12 + 170 + 608) * M);
  EXPECT_EQ(meshlit::free_bytes_in_huge_blocks(buddyinfo, 4096, 4 * M), (12 + 608) * M);
}

TEST(FreeHugeBlocks, textNotInTheFormCountsNothing) {
  constexpr std::size_t M = std::size_t(1) << 20;
  EXPECT_EQ(meshlit::free_bytes_in_huge_blocks("", 4096, 2 * M), 0u);
  EXPECT_EQ(meshlit::free_bytes_in_huge_blocks("no such file\n", 4096, 2 * M), 0u);
  EXPECT_EQ(meshlit::free_bytes_in_huge_blocks(
                "Node 0, zone Normal 0 0 0 0 0 0 0 0 0 7 x 3\n", 4096, 2 * M), 0u);
}

// Under AddressSanitizer reserve_huge_page_heap reserves nothing (its malloc is not glibc's).
#if defined(MESHLIT_ASAN)
TEST(HugePageHeap, underAddressSanitizerNothingIsReserved) {
  EXPECT_EQ(reserve_huge_page_heap(std::size_t(64) << 20, nullptr, 0), HugePageHeap::refused);
}
#else

namespace {

// The kernel's record of the mapping that holds `p`: its VmFlags line and its resident KiB.
struct Mapping {
  bool found = false;
  std::string flags;
  long rss_kib = 0;
};

Mapping mapping_of(const void* p) {
  const auto address = reinterpret_cast<std::uintptr_t>(p);
  std::ifstream smaps("/proc/self/smaps");
  Mapping m;
  bool inside = false;
  for (std::string line; std::getline(smaps, line);) {
    unsigned long begin = 0, end = 0;
    const bool header = std::sscanf(line.c_str(), "%lx-%lx ", &begin, &end) == 2 &&
                        line.find(':') > line.find(' ');
    if (header) {
      if (inside) break;
      inside = address >= begin && address < end;
      m.found = m.found || inside;
      continue;
    }
    if (!inside) continue;
    if (line.rfind("VmFlags:", 0) == 0) m.flags = line.substr(8) + " ";
    if (line.rfind("Rss:", 0) == 0) m.rss_kib = std::atol(line.c_str() + 4);
  }
  return m;
}

bool marked_huge(const void* p) { return mapping_of(p).flags.find(" hg ") != std::string::npos; }

// The middle of a block: its first bytes may lie in the heap's unaligned start, below the
// first 2 MiB boundary that the marked range begins at.
const void* middle(const void* block, std::size_t bytes) {
  return static_cast<const char*>(block) + bytes / 2;
}

long resident_kib() {
  std::ifstream status("/proc/self/status");
  for (std::string line; std::getline(status, line);)
    if (line.rfind("VmRSS:", 0) == 0) return std::atol(line.c_str() + 6);
  return -1;
}

constexpr std::size_t MiB = std::size_t(1) << 20;

// Writes every page of a block, through volatile so that the compiler keeps the writes to a
// block that is freed next.
void touch(char* block, std::size_t bytes) {
  volatile char* bytes_of = block;
  for (std::size_t i = 0; i < bytes; i += 4096) bytes_of[i] = 1;
}

}  // namespace


TEST(HugePageHeap, smallAndLargeBlocksAfterItComeFromTheMarkedRange) {
  ASSERT_EQ(reserve_huge_page_heap(256 * MiB, nullptr, 0), HugePageHeap::reserved);
  // 8 MiB is below glibc's mmap threshold, 48 MiB above it (OpenMesh's edges at 1M faces):
  // both must come from the heap that was marked, not from mappings of their own.
  void* below = std::malloc(8 * MiB);
  void* above = std::malloc(48 * MiB);
  ASSERT_TRUE(below && above);
  EXPECT_TRUE(marked_huge(middle(below, 8 * MiB))) << mapping_of(middle(below, 8 * MiB)).flags;
  EXPECT_TRUE(marked_huge(middle(above, 48 * MiB))) << mapping_of(middle(above, 48 * MiB)).flags;
  std::free(above);
  std::free(below);
}

TEST(HugePageHeap, reservingTouchesNoPage) {
  const long before = resident_kib();
  ASSERT_EQ(reserve_huge_page_heap(512 * MiB, nullptr, 0), HugePageHeap::reserved);
  EXPECT_LT(resident_kib() - before, 8 * 1024) << "KiB resident before " << before;
}

TEST(HugePageHeap, freedBlocksAreReusedNotReturned) {
  ASSERT_EQ(reserve_huge_page_heap(256 * MiB, nullptr, 0), HugePageHeap::reserved);
  char* first = static_cast<char*>(std::malloc(40 * MiB));
  ASSERT_TRUE(first);
  touch(first, 40 * MiB);
  std::free(first);
  const long after_free = resident_kib();
  char* second = static_cast<char*>(std::malloc(40 * MiB));
  ASSERT_TRUE(second);
  touch(second, 40 * MiB);
  // The second block lies in the pages the first gave back: no new resident memory.
  EXPECT_LT(resident_kib() - after_free, 4 * 1024);
  std::free(second);
}

TEST(HugePageHeap, zeroTurnsItOff) {
  EXPECT_EQ(reserve_huge_page_heap(256 * MiB, "0", 0), HugePageHeap::turned_off);
  void* block = std::malloc(8 * MiB);
  ASSERT_TRUE(block);
  EXPECT_FALSE(marked_huge(middle(block, 8 * MiB))) << mapping_of(middle(block, 8 * MiB)).flags;
  std::free(block);
}

TEST(HugePageHeap, tooFewFreeHugeBlocksReserveNothing) {
  EXPECT_EQ(reserve_huge_page_heap(256 * MiB, nullptr, SIZE_MAX),
            HugePageHeap::too_few_free);
  void* block = std::malloc(8 * MiB);
  ASSERT_TRUE(block);
  EXPECT_FALSE(marked_huge(middle(block, 8 * MiB))) << mapping_of(middle(block, 8 * MiB)).flags;
  std::free(block);
}

TEST(HugePageHeap, anyOtherSettingLeavesItOn) {
  EXPECT_EQ(reserve_huge_page_heap(64 * MiB, "1", 0), HugePageHeap::reserved);
}

#endif
