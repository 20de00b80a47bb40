// The dispatch by extension, read_file_bytes, and meshes from arrays. meshlit's own parsers
// are one file each (read_obj.cpp, read_off.cpp, read_ply.cpp, read_stl.cpp, sharing
// text_cursor.hpp); .om is read_om.cpp, .vtp and .vtk read_vtk.cpp.

#include "meshio/read.hpp"

#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstring>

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

std::string read_file_bytes(const std::string& path) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) throw InputError(path, "", std::string("cannot open: ") + std::strerror(errno));
  std::string bytes;
  char buf[1 << 16];
  std::size_t n;
  if (std::fseek(f, 0, SEEK_END) == 0) {
    long size = std::ftell(f);
    if (size > 0) bytes.reserve(std::size_t(size));
    std::rewind(f);
  }
  while ((n = std::fread(buf, 1, sizeof buf, f)) > 0) bytes.append(buf, n);
  const bool failed = std::ferror(f);
  const int err = errno;
  std::fclose(f);
  if (failed) throw InputError(path, "", std::string("cannot read: ") + std::strerror(err));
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

LoadedMesh read_mesh_file(const std::string& path) {
  const std::string ext = lowercase_extension(path);
  LoadedMesh out;
  out.path = path;
  if (ext == "om") {
    out.format = "om";
    detail::read_om(path, out);
    return out;
  }
  const bool ours = ext == "obj" || ext == "off" || ext == "ply" || ext == "stl";
  if (!ours && ext != "vtp" && ext != "vtk")
    throw InputError(
        path, "",
        (ext.empty() ? std::string("no file extension") : "unknown mesh format '." + ext + "'") +
            " (expected one of " + mesh_extensions() + ")");
  if (ours) return read_mesh_bytes(read_file_bytes(path), ext, path);
  MeshBuilder b(out, path);
  OmerrCapture quiet;  // OpenMesh prints a line for every face it refuses; the report says it
  out.format = ext;
  detail::read_vtk_polydata(path, ext == "vtp", b);
  b.finish();
  return out;
}

LoadedMesh read_mesh_bytes(const std::string& bytes, const std::string& format,
                           const std::string& name) {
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
  b.finish();
  return out;
}

}  // namespace meshlit
