#pragma once
// Internal to meshio: meshlit's own parsers, one file each (read_obj.cpp, read_off.cpp,
// read_ply.cpp, read_stl.cpp), called by read_mesh_bytes (read.cpp) with the whole file in
// memory. Each adds the file's vertices and faces to `b` and throws InputError on bad input.

#include <string>

#include "meshio/builder.hpp"
#include "meshio/mesh.hpp"

namespace meshlit::detail {

void read_obj(const std::string& bytes, MeshBuilder& b);
void read_off(const std::string& bytes, MeshBuilder& b);
void read_stl(const std::string& bytes, MeshBuilder& b);
// Also sets out.format to "ply-ascii", "ply-binary-le" or "ply-binary-be".
void read_ply(const std::string& bytes, MeshBuilder& b, LoadedMesh& out);

}  // namespace meshlit::detail
