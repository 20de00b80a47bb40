#pragma once
// Every file meshlit writes (meshes, images, shaders, scenes, the study's tables) is written
// whole or not at all, through AtomicFile (docs/reliability.md, "Outputs"):
//   - the output must be a regular file or not exist: a device, FIFO, socket or directory is
//     refused (OutputError) without being opened; a symlink is written through to its final
//     target, which is replaced beside itself (the link stays a link);
//   - the bytes go to an unnamed file in the target's folder (open(dir, O_TMPFILE)), given the
//     target's name only by commit(), so a writer killed even by SIGKILL leaves nothing; where
//     the filesystem has no O_TMPFILE, to a hidden ".NAME.meshlit-XXXXXX" beside it (NAME
//     shortened so that the name fits in NAME_MAX), removed on SIGINT, SIGTERM and SIGHUP;
//   - commit() checks every write, fsyncs, then links (or renames) over the target; a failure
//     anywhere is OutputError naming the output and the cause, and keeps the previous file;
//   - a file replaced keeps its permission bits; a new one gets 0666 less the umask.
// MESHLIT_NO_TMPFILE=1 in the environment forces the hidden-name way (for the tests).

#include <cstddef>
#include <cstdio>
#include <string>

namespace meshlit {

// Throws OutputError when `path` cannot be an output: not a regular file (after symlinks),
// or its folder missing or not a folder. For commands that can refuse early, before work.
void check_output(const std::string& path);

class AtomicFile {
 public:
  // Creates the temporary file (OutputError if the output cannot be written at all).
  explicit AtomicFile(const std::string& path);
  // Discards the temporary file unless commit() succeeded.
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  // A buffered stream on the file. Its first failed write is kept and reported by commit();
  // later writes are dropped. Do not fclose it.
  std::FILE* stream();
  // Writes all the bytes, or OutputError.
  void write(const void* data, std::size_t size);
  // Checks that every write succeeded, fsyncs, and gives the file the output's name.
  void commit();

  const std::string& path() const { return path_; }      // as given
  const std::string& target() const { return target_; }  // the file replaced (symlinks resolved)
  bool unnamed() const { return unnamed_; }              // O_TMPFILE (else a hidden name)

 private:
  [[noreturn]] void fail(const char* what, int error) const;
  static long cookie_write(void* self, const char* data, std::size_t size);

  std::string path_, target_, dir_, name_, temporary_;
  bool exists_ = false, unnamed_ = false, committed_ = false;
  unsigned mode_ = 0;  // the replaced file's permission bits
  int fd_ = -1;
  int slot_ = -1;       // the signal registry's slot for temporary_
  int error_ = 0;       // the first failed write's errno
  std::FILE* stream_ = nullptr;
};

// The whole of `bytes` to `path` through an AtomicFile.
void write_file_atomically(const std::string& path, const void* bytes, std::size_t size);
inline void write_file_atomically(const std::string& path, const std::string& bytes) {
  write_file_atomically(path, bytes.data(), bytes.size());
}

namespace detail {
// The hidden temporary name for `name`: ".NAME.meshlit-" + suffix, NAME cut (at a UTF-8
// character boundary) so that the whole fits in `name_max` bytes.
std::string temporary_name(const std::string& name, const std::string& suffix,
                           std::size_t name_max = 255);
// Writes all `size` bytes to `fd` (short writes continued, EINTR retried); false with errno.
bool write_all(int fd, const void* data, std::size_t size);
}  // namespace detail

}  // namespace meshlit
