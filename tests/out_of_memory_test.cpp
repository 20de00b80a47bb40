// Memory running out while a file is read: read_mesh_file turns the std::bad_alloc into an
// InputError naming the file ("FILE: not enough memory to read it", exit 3 from every command)
// instead of letting "std::bad_alloc" reach the user with no file. Its own test program: it
// replaces the global operator new, to fail one allocation on demand.

#include <cstddef>
#include <cstdlib>
#include <new>
#include <string>
#include <sys/stat.h>

#include <gtest/gtest.h>

#include "meshio/errors.hpp"
#include "meshio/read.hpp"

namespace {
// The next allocation of at least this many bytes fails (once); 0: none does.
std::size_t g_fail_from = 0;
bool g_failed = false;
}  // namespace

void* operator new(std::size_t n) {
  if (g_fail_from != 0 && n >= g_fail_from) {
    g_fail_from = 0;
    g_failed = true;
    throw std::bad_alloc();
  }
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace {

std::string data(const std::string& name) { return std::string(MESHLIT_TEST_DATA) + "/" + name; }

// The first allocation as large as the file (its bytes, read whole) fails, in each reader.
TEST(OutOfMemory, aReaderThatRunsOutOfMemoryNamesTheFile) {
  for (const char* f : {"ok_cube.obj", "ok_cube.off", "ok_cube_ascii.ply", "ok_cube_binary.stl",
                        "ok_cube.om", "ok_cube_binary.vtk", "ok_cube_binary.vtp"}) {
    const std::string path = data(f);
    struct stat st {};
    ASSERT_EQ(stat(path.c_str(), &st), 0) << f;
    g_failed = false;
    g_fail_from = std::size_t(st.st_size);
    try {
      (void)meshlit::read_mesh_file(path);
      g_fail_from = 0;
      ADD_FAILURE() << f << ": read without error" << (g_failed ? "" : " (no allocation failed)");
    } catch (const meshlit::InputError& e) {
      g_fail_from = 0;
      EXPECT_TRUE(g_failed) << f << ": " << e.what();
      EXPECT_EQ(e.file(), path);
      EXPECT_EQ(e.place(), "");
      EXPECT_EQ(e.cause(), "not enough memory to read it") << e.what();
    } catch (const std::bad_alloc&) {
      g_fail_from = 0;
      ADD_FAILURE() << f << ": std::bad_alloc escaped read_mesh_file";
    }
  }
}

}  // namespace
