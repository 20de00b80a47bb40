// The dispatch by extension, read_file_bytes, and meshes from arrays. meshlit's own parsers
// are one file each (read_obj.cpp, read_off.cpp, read_ply.cpp, read_stl.cpp, sharing
// text_cursor.hpp); .om is read_om.cpp, .vtp and .vtk read_vtk.cpp.

#include "meshio/read.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstdint>
#include <cstring>
#include <new>

#include "meshio/builder.hpp"
#include "meshio/omerr_capture.hpp"
#include "meshio/parsers.hpp"

namespace meshlit {

namespace detail {
// In read_vtk.cpp, so that VTK's headers stay out of here.
void read_vtk_polydata(const std::string& path, bool xml, MeshBuilder& b);
// In read_om.cpp.
void read_om(const std::string& path, LoadedMesh& out);
}  // namespace detail

using detail::MeshBuilder;
using detail::OmerrCapture;
using detail::Place;

std::string lowercase_extension(const std::string& path) {
  const std::size_t slash = path.find_last_of('/');
  const std::size_t dot = path.find_last_of('.');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return {};
  std::string ext = path.substr(dot + 1);
  for (char& ch : ext) ch = char(std::tolower(static_cast<unsigned char>(ch)));
  return ext;
}

const char* mesh_extensions() {
  return ".obj .off .ply .stl .om .vtp .vtk";
}

namespace {

[[noreturn]] void not_a_regular_file(const std::string& path, mode_t mode) {
  if (S_ISDIR(mode)) throw InputError(path, "", "is a directory");
  const char* kind = S_ISFIFO(mode)   ? "a FIFO"
                     : S_ISCHR(mode)  ? "a character device"
                     : S_ISBLK(mode)  ? "a block device"
                     : S_ISSOCK(mode) ? "a socket"
                                      : "of an unknown type";
  throw InputError(path, "", std::string("is not a regular file (") + kind + ")");
}

// "16 MiB", "2 GiB", or a number of bytes.
std::string size_text(std::size_t n) {
  if (n >= (std::size_t(1) << 30) && n % (std::size_t(1) << 30) == 0)
    return std::to_string(n >> 30) + " GiB";
  if (n >= (std::size_t(1) << 20) && n % (std::size_t(1) << 20) == 0)
    return std::to_string(n >> 20) + " MiB";
  return std::to_string(n) + " bytes";
}

class FileDescriptor {
 public:
  explicit FileDescriptor(int fd) : fd_(fd) {}
  ~FileDescriptor() {
    if (fd_ >= 0) ::close(fd_);
  }
  FileDescriptor(const FileDescriptor&) = delete;
  FileDescriptor& operator=(const FileDescriptor&) = delete;
  int get() const { return fd_; }
  int release() {
    const int fd = fd_;
    fd_ = -1;
    return fd;
  }

 private:
  int fd_;
};

// `path` opened for reading, known to be a regular file; its fstat in `st`.
int open_regular_file(const std::string& path, struct stat& st) {
  // O_NONBLOCK: opening a FIFO would otherwise wait for a writer (forever); O_NOCTTY: a
  // terminal does not become ours.
  int fd;
  do {
    fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_NOCTTY | O_CLOEXEC);
  } while (fd < 0 && errno == EINTR);
  if (fd < 0) {
    const int err = errno;
    // A socket cannot be opened at all (ENXIO): say what it is rather than "No such device".
    struct stat what;
    if (::stat(path.c_str(), &what) == 0 && !S_ISREG(what.st_mode))
      not_a_regular_file(path, what.st_mode);
    throw InputError(path, "", std::string("cannot open: ") + std::strerror(err));
  }
  FileDescriptor guard(fd);
  if (::fstat(fd, &st) != 0)
    throw InputError(path, "", std::string("cannot read: ") + std::strerror(errno));
  // What was opened decides, whatever the path names now.
  if (!S_ISREG(st.st_mode)) not_a_regular_file(path, st.st_mode);
  // Reading a regular file never waits; the flag is cleared all the same, as it was only
  // meant for the open.
  const int flags = ::fcntl(fd, F_GETFL);
  if (flags < 0 || ::fcntl(fd, F_SETFL, flags & ~O_NONBLOCK) < 0)
    throw InputError(path, "", std::string("cannot read: ") + std::strerror(errno));
  return guard.release();
}

}  // namespace

std::string read_file_bytes(const std::string& path, std::size_t max_bytes) {
  struct stat st;
  FileDescriptor fd(open_regular_file(path, st));
  auto too_large = [&](const std::string& how_much) {
    throw InputError(path, "",
                     how_much + " more than the " + size_text(max_bytes) +
                         " meshlit reads for this kind of file");
  };
  const std::size_t size = st.st_size > 0 ? std::size_t(st.st_size) : 0;
  if (size > max_bytes) too_large("is " + std::to_string(size) + " bytes,");
  // Room for one byte more than the file should have, so that a file that holds more (one
  // that grows, or /proc's, whose size is 0) is seen: reads stop at max_bytes + 1 bytes.
  const std::size_t stop = max_bytes < SIZE_MAX ? max_bytes + 1 : max_bytes;
  std::string bytes(std::min(stop, size > 0 ? size + 1 : std::size_t(1) << 16), '\0');
  std::size_t n = 0;
  for (;;) {
    if (n == bytes.size()) {
      if (n >= stop) too_large("holds");
      bytes.resize(std::min(stop, std::max(2 * n, std::size_t(1) << 16)));
    }
    const ssize_t got = ::read(fd.get(), &bytes[n], bytes.size() - n);
    if (got < 0) {
      if (errno == EINTR) continue;
      throw InputError(path, "", std::string("cannot read: ") + std::strerror(errno));
    }
    if (got == 0) break;
    n += std::size_t(got);
  }
  bytes.resize(n);
  return bytes;
}

LoadedMesh mesh_from_polygons(const std::vector<std::array<double, 3>>& points,
                              const std::vector<std::vector<int>>& faces, const std::string& name) {
  LoadedMesh out;
  out.format = "generated";
  MeshBuilder b(out, name);
  OmerrCapture quiet;
  b.reserve(points.size(), faces.size());
  for (std::size_t i = 0; i < points.size(); ++i)
    b.add_vertex(points[i][0], points[i][1], points[i][2], Place{0, i, "vertex"});
  std::vector<std::uint32_t> idx;
  for (std::size_t f = 0; f < faces.size(); ++f) {
    idx.clear();
    for (int i : faces[f]) {
      if (i < 0 || std::size_t(i) >= points.size()) b.bad_index(i, Place{0, f});
      idx.push_back(std::uint32_t(i));
    }
    b.add_face(idx.data(), idx.size(), Place{0, f});
  }
  b.finish();
  return out;
}

namespace {
// Each returns one named object only (or a prvalue), so that it is built in the caller's place:
// a LoadedMesh that moves is copied (mesh.hpp), and read_mesh_file mixing `return out;` with
// other returns had copied every .om, .vtp and .vtk mesh once.
LoadedMesh read_om_file(const std::string& path) {
  LoadedMesh out;
  out.path = path;
  out.format = "om";
  detail::read_om(path, out);
  return out;
}

LoadedMesh read_vtk_file(const std::string& path, const std::string& ext) {
  LoadedMesh out;
  out.path = path;
  MeshBuilder b(out, path);
  OmerrCapture quiet;  // OpenMesh prints a line for every face it refuses; the report says it
  out.format = ext;
  detail::read_vtk_polydata(path, ext == "vtp", b);
  b.finish();
  return out;
}
}  // namespace

namespace {
// `release`, when given, is `bytes` itself, which the caller no longer needs: it is let go
// between the parse and the join, so that the join's scratch reuses its pages (a 1M-face
// PLY's 25 MB) instead of faulting in fresh ones. Nothing the parse made points into it.
LoadedMesh read_our_format(const std::string& bytes, std::string* release,
                           const std::string& format, const std::string& name) {
  LoadedMesh out;
  out.path = name;
  out.format = format;
  MeshBuilder b(out, name);
  OmerrCapture quiet;
  if (format == "obj")
    detail::read_obj(bytes, b);
  else if (format == "off")
    detail::read_off(bytes, b);
  else if (format == "stl")
    detail::read_stl(bytes, b);
  else if (format == "ply")
    detail::read_ply(bytes, b, out);
  else
    throw InputError(name, "", "read_mesh_bytes reads obj, off, ply, stl; not '" + format + "'");
  if (release) std::string().swap(*release);
  b.finish();
  return out;
}

LoadedMesh read_mesh_file_unguarded(const std::string& path) {
  const std::string ext = lowercase_extension(path);
  if (ext == "om") return read_om_file(path);
  const bool ours = ext == "obj" || ext == "off" || ext == "ply" || ext == "stl";
  if (!ours && ext != "vtp" && ext != "vtk")
    throw InputError(
        path, "",
        (ext.empty() ? std::string("no file extension") : "unknown mesh format '." + ext + "'") +
            " (expected one of " + mesh_extensions() + ")");
  if (ours) {
    std::string bytes = read_file_bytes(path);
    return read_our_format(bytes, &bytes, ext, path);  // a prvalue: built in the caller's place
  }
  return read_vtk_file(path, ext);
}
}  // namespace

// The checks size nothing by what a file says, but memory can still run out (VTK's own
// allocations, a limit lowered while reading): the file is named, not a bare "std::bad_alloc".
LoadedMesh read_mesh_file(const std::string& path) {
  try {
    return read_mesh_file_unguarded(path);  // a prvalue: built in the caller's place
  } catch (const std::bad_alloc&) {
    throw InputError(path, "", "not enough memory to read it");
  }
}

LoadedMesh read_mesh_bytes(const std::string& bytes, const std::string& format,
                           const std::string& name) {
  return read_our_format(bytes, nullptr, format, name);
}

}  // namespace meshlit
