#pragma once
// Reading a mesh file into the one polygonal mesh type (mesh.hpp).
//
// Formats, chosen by the file's extension (case-insensitive):
//   .obj .off .ply (ASCII, binary little- and big-endian) .stl (ASCII, binary)
//       meshlit's own parsers: coordinates parsed exactly into doubles (std::from_chars),
//       every change to a face counted and described in LoadedMesh::report;
//   .om  OpenMesh's reader;   .vtp .vtk (legacy)  VTK's polydata readers.
// Polygons stay polygons: nothing is triangulated (VTK triangle strips excepted).
//
// Faces: consecutive repeats of an index are removed (a b b c -> a b c); a face left with
// fewer than 3 vertices, or naming a vertex twice, is dropped; a face OpenMesh refuses
// (a complex edge or vertex, e.g. a third face on an edge or a flipped neighbour) is kept
// with copies of its vertices, mapped back to the file's index by LoadedMesh::file_vertex.
// OBJ `vn` and PLY/OFF nx,ny,nz normals are kept in LoadedMesh::file_corner_normals.
//
// Errors, as InputError naming the file and the place: the file is missing or unreadable,
// its extension unknown, its content truncated or malformed, a coordinate NaN or infinite,
// a face index out of range, or no face left to show.

#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include "meshio/mesh.hpp"

namespace meshlit {

// The extensions read_mesh_file accepts, for help texts: ".obj .off .ply .stl .om .vtp .vtk".
const char* mesh_extensions();

LoadedMesh read_mesh_file(const std::string& path);

// The same for bytes already in memory, in `format` "obj", "off", "ply" or "stl" (meshlit's
// own parsers); `name` stands for the file in errors. The fuzz targets come in here.
LoadedMesh read_mesh_bytes(const std::string& bytes, const std::string& format,
                           const std::string& name);

// A mesh from arrays in memory, by the same face rules (and report) as a file; `name` stands
// for the file in messages. Indices out of range are an InputError.
LoadedMesh mesh_from_polygons(const std::vector<std::array<double, 3>>& points,
                              const std::vector<std::vector<int>>& faces, const std::string& name);

// The part of `path` after the last dot of its file name, lowercased ("" if none).
std::string lowercase_extension(const std::string& path);

// The most read_file_bytes reads from one file unless told otherwise: 2 GiB, far beyond any
// mesh meshlit is meant for (the builder also refuses a mesh the memory available cannot hold).
constexpr std::size_t kMaxInputFileBytes = std::size_t(2) << 30;

// The whole of a file as bytes, at most `max_bytes` of them. Every input file (meshes, scenes,
// MTL) comes in here. The file is opened (O_NONBLOCK: opening a FIFO does not wait for a
// writer), then fstat decides: only a regular file is read (a symbolic link to one is
// followed). InputError, naming the file, when it cannot be opened or read, "is a directory",
// "is not a regular file (a FIFO)" (a character device, a block device, a socket), or when it
// holds more than max_bytes: the limit bounds what is read, as it is read (a file that grows,
// or whose size fstat does not know, stops there too).
std::string read_file_bytes(const std::string& path, std::size_t max_bytes = kMaxInputFileBytes);

}  // namespace meshlit
