#pragma once
// Errors about input: a file a user gave us that cannot be used. Caller bugs are asserts.

#include <cstddef>
#include <stdexcept>
#include <string>
#include <string_view>

namespace meshlit {

// `text` with every control byte (below 0x20, and 0x7f) written as \xNN: what a file says
// is echoed into a terminal, and an escape sequence from a hostile file must not act there.
std::string printable(std::string_view text);

// A file that cannot be read as asked: `file`, `place` ("line 12", "face 3", "byte 84",
// "header", "" where the file as a whole is at fault) and `cause`. what() is the one line a
// user sees: "FILE:PLACE: CAUSE" (or "FILE: CAUSE"), each part printable().
class InputError : public std::runtime_error {
 public:
  InputError(std::string file, std::string place, std::string cause);
  const std::string& file() const { return file_; }
  const std::string& place() const { return place_; }
  const std::string& cause() const { return cause_; }

 private:
  std::string file_, place_, cause_;
};

// Rendering could not be done (no GL context, a shader that does not compile): exit code 4.
class RenderError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// An output that cannot be written (a missing folder, a full disk, not a regular file): not
// bad input, exit code 1. what() is "FILE: CAUSE", FILE as the user named it.
class OutputError : public std::runtime_error {
 public:
  OutputError(const std::string& file, const std::string& cause)
      : std::runtime_error(printable(file) + ": " + printable(cause)), file_(file) {}
  const std::string& file() const { return file_; }

 private:
  std::string file_;
};

// Memory this process can still have, in bytes, for the limits that refuse work instead of
// exhausting it: the machine's MemAvailable, less where the process's address-space limit
// (RLIMIT_AS, ulimit -v) or its cgroup's memory.max leaves less. 0 when none is known.
std::size_t available_memory();

// Its cgroup part, from files in the layout of /proc/self/cgroup and /sys/fs/cgroup (given, so
// that a test can make them): memory.max less memory.current, the page cache (memory.stat's
// "file") counted as free; SIZE_MAX where there is no cgroup v2 limit to read.
std::size_t cgroup_memory_left(const std::string& proc_cgroup, const std::string& sys_cgroup);

// Exit codes shared by every meshlit command (documented in README.md).
enum ExitCode : int {
  kExitOk = 0,
  kExitOther = 1,  // anything else, among it an output that cannot be written (OutputError)
  kExitUsage = 2,
  kExitBadInput = 3,
  kExitRenderFailed = 4
};

}  // namespace meshlit
