// AtomicFile (meshio/atomic_file.hpp): what may be replaced, what is left after a failure or
// a signal, and every write checked, on real files in a fresh folder. Each case runs both
// ways: with O_TMPFILE (an unnamed file) and with the hidden temporary name
// (MESHLIT_NO_TMPFILE=1, as on a filesystem without O_TMPFILE).

#include <gtest/gtest.h>

#include <cerrno>
#include <cstdint>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <filesystem>
#include <set>
#include <sstream>
#include <string>

#include <dirent.h>
#include <fcntl.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "meshio/atomic_file.hpp"
#include "meshio/errors.hpp"

namespace meshlit {
namespace {

std::set<std::string> entries(const std::string& dir) {
  std::set<std::string> names;
  if (DIR* d = ::opendir(dir.c_str())) {
    while (const dirent* e = ::readdir(d))
      if (std::strcmp(e->d_name, ".") != 0 && std::strcmp(e->d_name, "..") != 0)
        names.insert(e->d_name);
    ::closedir(d);
  }
  return names;
}

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void put(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

class AtomicFileTest : public ::testing::TestWithParam<bool> {
 protected:
  void SetUp() override {
    std::string tmpl = ::testing::TempDir() + "meshlit-atomic-XXXXXX";
    ASSERT_NE(::mkdtemp(tmpl.data()), nullptr);
    dir_ = tmpl;
    if (named()) ::setenv("MESHLIT_NO_TMPFILE", "1", 1);
  }
  void TearDown() override {
    ::unsetenv("MESHLIT_NO_TMPFILE");
    std::system(("rm -rf '" + dir_ + "'").c_str());
  }
  bool named() const { return GetParam(); }
  std::string at(const std::string& name) const { return dir_ + "/" + name; }
  // The OutputError's message, or "" when `f` throws nothing.
  template <class F>
  static std::string error_of(F f) {
    try {
      f();
    } catch (const OutputError& e) {
      return e.what();
    }
    return "";
  }
  std::string dir_;
};

INSTANTIATE_TEST_SUITE_P(Both, AtomicFileTest, ::testing::Values(false, true),
                         [](const auto& info) { return info.param ? "named" : "unnamed"; });

TEST_P(AtomicFileTest, newFileWrittenAndNothingElse) {
  AtomicFile f(at("a.txt"));
  EXPECT_EQ(f.unnamed(), !named());
  std::fprintf(f.stream(), "hello %d\n", 42);
  f.write("raw", 3);
  f.commit();
  EXPECT_EQ(slurp(at("a.txt")), "hello 42\nraw");
  EXPECT_EQ(entries(dir_), std::set<std::string>{"a.txt"});
}

TEST_P(AtomicFileTest, replacesExistingKeepingItsMode) {
  put(at("a.txt"), "old");
  ::chmod(at("a.txt").c_str(), 0640);
  write_file_atomically(at("a.txt"), std::string("new"));
  EXPECT_EQ(slurp(at("a.txt")), "new");
  struct stat st {};
  ASSERT_EQ(::stat(at("a.txt").c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 07777, 0640u);
  EXPECT_EQ(entries(dir_), std::set<std::string>{"a.txt"});
}

TEST_P(AtomicFileTest, notCommittedLeavesTheOldFileAndNoTemporary) {
  put(at("a.txt"), "old");
  {
    AtomicFile f(at("a.txt"));
    f.write("new new new", 11);
    // The hidden temporary is there while the file is open; the unnamed one never shows.
    EXPECT_EQ(entries(dir_).size(), named() ? 2u : 1u);
  }
  EXPECT_EQ(slurp(at("a.txt")), "old");
  EXPECT_EQ(entries(dir_), std::set<std::string>{"a.txt"});
  { AtomicFile f(at("b.txt")); }
  EXPECT_EQ(entries(dir_), std::set<std::string>{"a.txt"});
}

TEST_P(AtomicFileTest, devFullRefusedAndUnchanged) {
  EXPECT_NE(error_of([] { AtomicFile f("/dev/full"); })
                .find("/dev/full: is a character device, not a regular file"),
            std::string::npos);
  ASSERT_EQ(::symlink("/dev/full", at("full.png").c_str()), 0);
  EXPECT_NE(error_of([&] { write_file_atomically(at("full.png"), std::string("x")); })
                .find("full.png: is a character device"),
            std::string::npos);
  struct stat st {};
  ASSERT_EQ(::stat("/dev/full", &st), 0);
  EXPECT_TRUE(S_ISCHR(st.st_mode));
  ASSERT_EQ(::lstat(at("full.png").c_str(), &st), 0);
  EXPECT_TRUE(S_ISLNK(st.st_mode));
  EXPECT_EQ(entries(dir_), std::set<std::string>{"full.png"});
}

TEST_P(AtomicFileTest, fifoSocketAndDirectoryRefusedWithoutOpening) {
  ASSERT_EQ(::mkfifo(at("f.png").c_str(), 0644), 0);  // opening it would block
  EXPECT_NE(error_of([&] { AtomicFile f(at("f.png")); }).find("is a FIFO"), std::string::npos);
  ASSERT_EQ(::mkdir(at("d.png").c_str(), 0755), 0);
  EXPECT_NE(error_of([&] { AtomicFile f(at("d.png")); }).find("is a directory"),
            std::string::npos);
  EXPECT_NE(error_of([&] { AtomicFile f(at("d.png") + "/"); }).find("is a directory"),
            std::string::npos);
  EXPECT_EQ(entries(dir_), (std::set<std::string>{"d.png", "f.png"}));
  EXPECT_TRUE(entries(at("d.png")).empty());
}

TEST_P(AtomicFileTest, symlinkWrittenThroughToItsTarget) {
  ASSERT_EQ(::mkdir(at("t").c_str(), 0755), 0);
  put(at("t/target.txt"), "old");
  ASSERT_EQ(::symlink("t/target.txt", at("link.txt").c_str()), 0);  // relative to its folder
  ASSERT_EQ(::symlink("link.txt", at("link2.txt").c_str()), 0);     // a chain
  AtomicFile f(at("link2.txt"));
  EXPECT_EQ(f.target(), at("t/target.txt"));
  f.write("new", 3);
  f.commit();
  EXPECT_EQ(slurp(at("t/target.txt")), "new");
  struct stat st {};
  ASSERT_EQ(::lstat(at("link.txt").c_str(), &st), 0);
  EXPECT_TRUE(S_ISLNK(st.st_mode));
  ASSERT_EQ(::lstat(at("link2.txt").c_str(), &st), 0);
  EXPECT_TRUE(S_ISLNK(st.st_mode));
  EXPECT_EQ(entries(at("t")), std::set<std::string>{"target.txt"});
  // A dangling link: its target is created.
  ASSERT_EQ(::symlink("t/new.txt", at("dangling.txt").c_str()), 0);
  write_file_atomically(at("dangling.txt"), std::string("made"));
  EXPECT_EQ(slurp(at("t/new.txt")), "made");
  ASSERT_EQ(::symlink("loop.txt", at("loop.txt").c_str()), 0);
  EXPECT_NE(error_of([&] { AtomicFile g(at("loop.txt")); }).find("symbolic links"),
            std::string::npos);
}

TEST_P(AtomicFileTest, missingFolderAndFileAsFolder) {
  EXPECT_NE(error_of([&] { AtomicFile f(at("nope/x.png")); })
                .find("nope/x.png: cannot create: No such file or directory"),
            std::string::npos);
  put(at("file"), "x");
  EXPECT_NE(error_of([&] { AtomicFile f(at("file/x.png")); })
                .find("file/x.png: cannot create: Not a directory"),
            std::string::npos);
  EXPECT_NE(error_of([&] { check_output(at("nope/x.png")); }).find("No such file"),
            std::string::npos);
  EXPECT_EQ(error_of([&] { check_output(at("fine.png")); }), "");
  EXPECT_EQ(entries(dir_), std::set<std::string>{"file"});
}

// A legal 249-byte name: the temporary's name is shortened, never the output's.
TEST_P(AtomicFileTest, longestNamesWrittenAndReplaced) {
  const std::string name = std::string(245, 'n') + ".png";
  ASSERT_EQ(name.size(), 249u);
  write_file_atomically(at(name), std::string("one"));
  write_file_atomically(at(name), std::string("two"));  // replacing: a hidden name in between
  EXPECT_EQ(slurp(at(name)), "two");
  EXPECT_EQ(entries(dir_), std::set<std::string>{name});
  const std::string longest(255, 'l');
  write_file_atomically(at(longest), std::string("x"));
  write_file_atomically(at(longest), std::string("y"));
  EXPECT_EQ(entries(dir_), (std::set<std::string>{name, longest}));
}

TEST(AtomicFileName, temporaryNameFitsAndIsHidden) {
  EXPECT_EQ(detail::temporary_name("out.png", "AbC123"), ".out.png.meshlit-AbC123");
  for (std::size_t n : {1u, 200u, 239u, 240u, 249u, 255u}) {
    const std::string t = detail::temporary_name(std::string(n, 'a'), "AbC123");
    EXPECT_LE(t.size(), 255u) << n;
    EXPECT_EQ(t.front(), '.');
    EXPECT_EQ(t.substr(t.size() - 15), ".meshlit-AbC123");
  }
  // Cut at a character boundary: 'é' is two bytes.
  std::string accents;
  while (accents.size() < 250) accents += "\xc3\xa9";
  const std::string t = detail::temporary_name(accents, "AbC123");
  EXPECT_LE(t.size(), 255u);
  EXPECT_EQ((t.size() - 16) % 2, 0u) << "a character was cut in two";
}

// Writes that fail on a real filesystem, without privileges: a file size limit makes every
// write past it fail with EFBIG (SIGXFSZ ignored, as a shell's `trap '' XFSZ` does).
class FileSizeLimit {
 public:
  explicit FileSizeLimit(rlim_t bytes) {
    ::getrlimit(RLIMIT_FSIZE, &old_);
    old_handler_ = std::signal(SIGXFSZ, SIG_IGN);
    rlimit r = old_;
    r.rlim_cur = bytes;
    ::setrlimit(RLIMIT_FSIZE, &r);
  }
  ~FileSizeLimit() {
    ::setrlimit(RLIMIT_FSIZE, &old_);
    std::signal(SIGXFSZ, old_handler_);
  }

 private:
  rlimit old_{};
  void (*old_handler_)(int) = nullptr;
};

TEST_P(AtomicFileTest, failedWriteKeepsTheOldFileAndLeavesNothing) {
  put(at("a.obj"), "good");
  const std::string big(1 << 20, 'x');
  {
    FileSizeLimit limit(4096);
    EXPECT_NE(error_of([&] { write_file_atomically(at("a.obj"), big); })
                  .find("a.obj: cannot write: File too large"),
              std::string::npos);
    // Through the stream: the first failure is kept and commit() reports it.
    AtomicFile f(at("a.obj"));
    for (int i = 0; i < 100000; ++i) std::fprintf(f.stream(), "v %d %d %d\n", i, i, i);
    EXPECT_NE(error_of([&] { f.commit(); }).find("cannot write: File too large"),
              std::string::npos);
  }
  EXPECT_EQ(slurp(at("a.obj")), "good");
  EXPECT_EQ(entries(dir_), std::set<std::string>{"a.obj"});
}

// /dev/full accepts the open and fails every write: the writing AtomicFile does on its file.
TEST(AtomicFileWrites, devFullWritesFailWithENOSPC) {
  const int fd = ::open("/dev/full", O_WRONLY | O_CLOEXEC);
  if (fd < 0) GTEST_SKIP() << "no /dev/full";
  errno = 0;
  EXPECT_FALSE(detail::write_all(fd, "x", 1));
  EXPECT_EQ(errno, ENOSPC);
  ::close(fd);
  const int null = ::open("/dev/null", O_WRONLY | O_CLOEXEC);
  EXPECT_TRUE(detail::write_all(null, "x", 1));
  ::close(null);
}

// A hidden temporary is removed when SIGTERM or SIGINT ends the writer, which then dies of
// the signal; an unnamed one needs nothing (even SIGKILL leaves nothing).
TEST_P(AtomicFileTest, signalRemovesTheTemporary) {
  for (const int sig : {SIGTERM, SIGINT, SIGKILL}) {
    if (sig == SIGKILL && named()) continue;  // nothing can remove a name after SIGKILL
    const pid_t child = ::fork();
    ASSERT_GE(child, 0);
    if (child == 0) {
      AtomicFile f(at("out.obj"));
      f.write("partial", 7);
      if (named() && entries(dir_).size() != 1) ::_exit(3);  // the temporary should be there
      ::raise(sig);
      ::_exit(4);
    }
    int status = 0;
    ASSERT_EQ(::waitpid(child, &status, 0), child);
    ASSERT_TRUE(WIFSIGNALED(status)) << "exit " << WEXITSTATUS(status);
    EXPECT_EQ(WTERMSIG(status), sig);
    EXPECT_TRUE(entries(dir_).empty()) << "signal " << sig;
  }
}

}  // namespace
}  // namespace meshlit

// The cgroup part of the memory checks, on files laid out as /proc/self/cgroup and
// /sys/fs/cgroup: 1000000 bytes allowed, 900000 in use of which 800000 page cache (which the
// kernel gives back under the limit) leaves 900000; without memory.stat, 100000; "max" or no
// unified hierarchy, no limit. (Counting the cache as used, a container after a build would
// have refused work that fits.)
TEST(MemoryLimits, cgroupLeavesItsLimitLessWhatIsNotPageCache) {
  const std::string root = ::testing::TempDir() + "cgroup-" + std::to_string(::getpid());
  const std::string proc = root + "/proc-cgroup", sys = root + "/sys";
  ASSERT_EQ(std::system(("mkdir -p '" + sys + "/box'").c_str()), 0);
  auto put = [](const std::string& path, const std::string& text) { std::ofstream(path) << text; };
  put(proc, "4:memory:/v1-is-ignored\n0::/box\n");
  put(sys + "/box/memory.max", "1000000\n");
  put(sys + "/box/memory.current", "900000\n");
  EXPECT_EQ(meshlit::cgroup_memory_left(proc, sys), 100000u);
  put(sys + "/box/memory.stat", "anon 100000\nfile 800000\nkernel 0\n");
  EXPECT_EQ(meshlit::cgroup_memory_left(proc, sys), 900000u);
  put(sys + "/box/memory.max", "max\n");
  EXPECT_EQ(meshlit::cgroup_memory_left(proc, sys), SIZE_MAX);
  put(proc, "4:memory:/v1-is-ignored\n");
  EXPECT_EQ(meshlit::cgroup_memory_left(proc, sys), SIZE_MAX);
  std::filesystem::remove_all(root);
}
