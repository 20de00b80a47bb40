#include "meshio/atomic_file.hpp"

#include <atomic>
#include <cerrno>
#include <climits>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <mutex>

#include <fcntl.h>
#include <sys/random.h>
#include <sys/stat.h>
#include <unistd.h>

#include "meshio/errors.hpp"

namespace meshlit {
namespace {

// ---- the signal-safe registry of hidden temporary names, unlinked on SIGINT/SIGTERM/SIGHUP

constexpr int kSlots = 32;
enum : int { kFree = 0, kClaimed = 1, kArmed = 2 };
struct Slot {
  std::atomic<int> state{kFree};
  char path[PATH_MAX];
};
Slot g_slots[kSlots];
static_assert(std::atomic<int>::is_always_lock_free, "the signal handler reads these");

extern "C" void unlink_temporaries(int sig) {
  const int saved = errno;
  for (Slot& s : g_slots)
    if (s.state.load() == kArmed) ::unlink(s.path);
  // Die of the signal as if nothing had caught it (the exit status says so).
  struct sigaction dfl {};
  dfl.sa_handler = SIG_DFL;
  sigemptyset(&dfl.sa_mask);
  ::sigaction(sig, &dfl, nullptr);
  errno = saved;
  ::raise(sig);
}

void install_handlers() {
  static std::once_flag once;
  std::call_once(once, [] {
    for (const int sig : {SIGINT, SIGTERM, SIGHUP}) {
      struct sigaction old {};
      if (::sigaction(sig, nullptr, &old) != 0) continue;
      // A program that ignores or handles the signal itself keeps its choice.
      if ((old.sa_flags & SA_SIGINFO) || old.sa_handler != SIG_DFL) continue;
      struct sigaction sa {};
      sa.sa_handler = unlink_temporaries;
      sigemptyset(&sa.sa_mask);
      sa.sa_flags = 0;
      ::sigaction(sig, &sa, nullptr);
    }
  });
}

// A slot holding `path` (unlinked if a signal ends the process), or -1 when all are taken or
// the path is too long (the temporary is then only removed by the destructor).
int register_temporary(const std::string& path) {
  if (path.size() >= PATH_MAX) return -1;
  install_handlers();
  for (int i = 0; i < kSlots; ++i) {
    int expected = kFree;
    if (g_slots[i].state.compare_exchange_strong(expected, kClaimed)) {
      std::memcpy(g_slots[i].path, path.c_str(), path.size() + 1);
      g_slots[i].state.store(kArmed);
      return i;
    }
  }
  return -1;
}

void unregister_temporary(int& slot) {
  if (slot >= 0) g_slots[slot].state.store(kFree);
  slot = -1;
}

// ---- names

std::string random_suffix() {
  static const char digits[] = "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789";
  unsigned char r[6] = {};
  if (::getrandom(r, sizeof r, 0) != ssize_t(sizeof r)) {
    static std::atomic<unsigned> counter{0};
    const unsigned x = unsigned(::getpid()) * 2654435761u + counter++ * 40503u;
    for (int i = 0; i < 6; ++i) r[i] = static_cast<unsigned char>(x >> (4 * i));
  }
  std::string s(6, 'x');
  for (int i = 0; i < 6; ++i) s[std::size_t(i)] = digits[r[i] % 62];
  return s;
}

std::string join(const std::string& dir, const std::string& name) {
  return dir == "/" ? "/" + name : dir + "/" + name;
}

const char* kind_of(mode_t m) {
  if (S_ISDIR(m)) return "a directory";
  if (S_ISCHR(m)) return "a character device";
  if (S_ISBLK(m)) return "a block device";
  if (S_ISFIFO(m)) return "a FIFO";
  if (S_ISSOCK(m)) return "a socket";
  return "not a regular file";
}

struct Resolved {
  std::string target, dir, name;
  bool exists = false;
  mode_t mode = 0;
};

// Follows `path`'s symlinks to the file that would be replaced, checking that it is a regular
// file or absent. Never opens it (a FIFO would block, a device would be written).
Resolved resolve(const std::string& path) {
  if (path.empty()) throw OutputError(path, "no file name given");
  Resolved r;
  std::string p = path;
  for (int hops = 0;; ++hops) {
    struct stat st {};
    if (::lstat(p.c_str(), &st) != 0) {
      if (errno != ENOENT)
        throw OutputError(path, std::string("cannot create: ") + std::strerror(errno));
      break;  // absent: it is created
    }
    if (!S_ISLNK(st.st_mode)) {
      if (!S_ISREG(st.st_mode))
        throw OutputError(path, std::string("is ") + kind_of(st.st_mode) +
                                    ", not a regular file: not replaced");
      r.exists = true;
      r.mode = st.st_mode & 07777;
      break;
    }
    if (hops == 40) throw OutputError(path, std::string("cannot create: ") + std::strerror(ELOOP));
    std::string link(std::size_t(st.st_size > 0 ? st.st_size : PATH_MAX) + 1, '\0');
    const ssize_t n = ::readlink(p.c_str(), link.data(), link.size());
    if (n <= 0 || std::size_t(n) >= link.size())
      throw OutputError(path, std::string("cannot follow the link: ") +
                                  std::strerror(n < 0 ? errno : ENAMETOOLONG));
    link.resize(std::size_t(n));
    // A relative link is relative to the folder holding it.
    const std::size_t slash = p.find_last_of('/');
    p = link.front() == '/' || slash == std::string::npos ? link : p.substr(0, slash + 1) + link;
  }
  r.target = p;
  const std::size_t slash = p.find_last_of('/');
  r.dir = slash == std::string::npos ? "." : slash == 0 ? "/" : p.substr(0, slash);
  r.name = slash == std::string::npos ? p : p.substr(slash + 1);
  if (r.name.empty() || r.name == "." || r.name == "..")
    throw OutputError(path, "not a file name");
  return r;
}

bool tmpfile_disabled() {
  const char* v = std::getenv("MESHLIT_NO_TMPFILE");
  return v && *v && std::strcmp(v, "0") != 0;
}

}  // namespace

namespace detail {

std::string temporary_name(const std::string& name, const std::string& suffix,
                           std::size_t name_max) {
  const std::string head = ".", tail = ".meshlit-" + suffix;
  std::string kept = name;
  if (head.size() + kept.size() + tail.size() > name_max) {
    std::size_t n = name_max > head.size() + tail.size() ? name_max - head.size() - tail.size() : 0;
    while (n > 0 && (static_cast<unsigned char>(kept[n]) & 0xC0) == 0x80) --n;  // whole chars
    kept.resize(n);
  }
  return head + kept + tail;
}

bool write_all(int fd, const void* data, std::size_t size) {
  const char* p = static_cast<const char*>(data);
  while (size > 0) {
    const ssize_t n = ::write(fd, p, size);
    if (n < 0) {
      if (errno == EINTR) continue;
      return false;
    }
    if (n == 0) {  // not an error POSIX names; treat it as the disk being full
      errno = ENOSPC;
      return false;
    }
    p += n;
    size -= std::size_t(n);
  }
  return true;
}

}  // namespace detail

void check_output(const std::string& path) {
  const Resolved r = resolve(path);
  struct stat st {};
  if (::stat(r.dir.c_str(), &st) != 0)
    throw OutputError(path, std::string("cannot create: ") + std::strerror(errno));
  if (!S_ISDIR(st.st_mode))
    throw OutputError(path, std::string("cannot create: ") + std::strerror(ENOTDIR));
}

AtomicFile::AtomicFile(const std::string& path) : path_(path) {
  Resolved r = resolve(path);
  target_ = std::move(r.target);
  dir_ = std::move(r.dir);
  name_ = std::move(r.name);
  exists_ = r.exists;
  mode_ = r.mode;
  if (!tmpfile_disabled() && ::access("/proc/self/fd", X_OK) == 0) {
    fd_ = ::open(dir_.c_str(), O_TMPFILE | O_WRONLY | O_CLOEXEC, 0666);
    if (fd_ >= 0) {
      unnamed_ = true;
      return;
    }
    // Only a filesystem (or kernel) without O_TMPFILE falls back; anything else is the answer.
    if (errno != EOPNOTSUPP && errno != EISDIR && errno != EINVAL)
      fail("cannot create", errno);
  }
  for (int attempt = 0; attempt < 100; ++attempt) {
    temporary_ = join(dir_, detail::temporary_name(name_, random_suffix()));
    slot_ = register_temporary(temporary_);
    fd_ = ::open(temporary_.c_str(), O_CREAT | O_EXCL | O_WRONLY | O_CLOEXEC, 0666);
    if (fd_ >= 0) return;
    const int e = errno;
    unregister_temporary(slot_);
    if (e != EEXIST) {
      temporary_.clear();
      fail("cannot create", e);
    }
  }
  temporary_.clear();
  fail("cannot create", EEXIST);
}

AtomicFile::~AtomicFile() {
  if (stream_) std::fclose(stream_);  // the cookie does not own fd_
  if (fd_ >= 0) ::close(fd_);
  if (!committed_ && !temporary_.empty()) ::unlink(temporary_.c_str());
  unregister_temporary(slot_);
}

void AtomicFile::fail(const char* what, int error) const {
  throw OutputError(path_, std::string(what) + ": " + std::strerror(error));
}

long AtomicFile::cookie_write(void* self, const char* data, std::size_t size) {
  auto* f = static_cast<AtomicFile*>(self);
  if (f->error_ != 0) return 0;  // the first failure is the one reported; stop writing
  if (!detail::write_all(f->fd_, data, size)) {
    f->error_ = errno;
    return 0;
  }
  return long(size);
}

std::FILE* AtomicFile::stream() {
  if (!stream_) {
    cookie_io_functions_t io{};
    io.write = [](void* c, const char* data, std::size_t size) -> ssize_t {
      return cookie_write(c, data, size);
    };
    stream_ = ::fopencookie(this, "w", io);
    if (!stream_) fail("cannot write", errno);
    std::setvbuf(stream_, nullptr, _IOFBF, 1 << 16);
  }
  return stream_;
}

void AtomicFile::write(const void* data, std::size_t size) {
  if (stream_ && std::fflush(stream_) != 0 && error_ == 0) error_ = errno ? errno : EIO;
  if (error_ == 0 && !detail::write_all(fd_, data, size)) error_ = errno;
  if (error_ != 0) fail("cannot write", error_);
}

void AtomicFile::commit() {
  if (committed_ || fd_ < 0) fail("cannot write", EBADF);
  if (stream_) {
    const bool flushed = std::fflush(stream_) == 0;
    if ((!flushed || std::ferror(stream_)) && error_ == 0) error_ = errno ? errno : EIO;
  }
  if (error_ != 0) fail("cannot write", error_);
  // Data errors that only a flush to the disk reveals (ENOSPC on delayed allocation, EIO).
  if (::fsync(fd_) != 0) fail("cannot write", errno);
  if (exists_) (void)::fchmod(fd_, mode_);  // a replaced file keeps its permission bits
  if (unnamed_) {
    const std::string self = "/proc/self/fd/" + std::to_string(fd_);
    bool linked = false;
    if (!exists_) {
      if (::linkat(AT_FDCWD, self.c_str(), AT_FDCWD, target_.c_str(), AT_SYMLINK_FOLLOW) == 0)
        linked = true;
      else if (errno != EEXIST)
        fail("cannot create", errno);
    }
    // Replacing: a hidden name first, renamed over the target (one atomic step).
    for (int attempt = 0; !linked && attempt < 100; ++attempt) {
      temporary_ = join(dir_, detail::temporary_name(name_, random_suffix()));
      slot_ = register_temporary(temporary_);
      if (::linkat(AT_FDCWD, self.c_str(), AT_FDCWD, temporary_.c_str(), AT_SYMLINK_FOLLOW) ==
          0) {
        linked = true;
        break;
      }
      const int e = errno;
      unregister_temporary(slot_);
      temporary_.clear();
      if (e != EEXIST) fail("cannot create", e);
    }
    if (!linked) fail("cannot create", EEXIST);
  }
  // The final close: after fsync it reports nothing about the data, but it is checked.
  const int fd = fd_;
  fd_ = -1;
  if (stream_) {
    std::fclose(stream_);
    stream_ = nullptr;
  }
  if (::close(fd) != 0 && errno != EINTR) fail("cannot write", errno);
  if (!temporary_.empty()) {
    if (::rename(temporary_.c_str(), target_.c_str()) != 0) fail("cannot replace", errno);
    temporary_.clear();
    unregister_temporary(slot_);
  }
  committed_ = true;
  // The new name itself, on the disk (best effort: not every filesystem syncs a folder).
  const int dir = ::open(dir_.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dir >= 0) {
    (void)::fsync(dir);
    ::close(dir);
  }
}

void write_file_atomically(const std::string& path, const void* bytes, std::size_t size) {
  AtomicFile f(path);
  f.write(bytes, size);
  f.commit();
}

}  // namespace meshlit
