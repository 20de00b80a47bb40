#pragma once
// OBJ material libraries (.mtl): the first material's Ka, Kd, Ks, Ke, Ns and d, as overrides of
// OpenGL's default material (the scene's "material" then overrides them field by field).
// Mapping: Ka, Kd, Ks, Ke are RGB (alpha 1; Kd's alpha is d, default 1); Ns is the specular
// exponent itself (shininess = Ns: both are the power of n.h in Blinn's form); Tr = 1 - d.
// A colour may be one number (g and b then equal r, as the MTL format has it) or `xyz X Y Z`
// (CIE XYZ, taken to linear sRGB by the D65 matrix and clamped to [0, 1]); `spectral` curves
// are not read and leave the field as it was. Other statements (maps, illum, Ni, Tf) are
// ignored. An error names the file and the line.

#include <string>

#include "lighting/scene.hpp"

namespace meshlit {

MaterialOverrides read_mtl_file(const std::string& path);

// The material library an OBJ's `mtllib` names, as a path beside the OBJ, or "" when nothing
// it names is there. `mtllib` may list several files (the OBJ format's reading): the whole
// text is tried first (a name with spaces), then each space-separated name in turn; the first
// that exists is the library (meshlit reads one material, the first of it). One that exists
// but is not a regular file is still chosen: reading it is the error that says so.
std::string material_library_path(const std::string& obj_path, const std::string& mtllib);

// read_mtl_file(library), its errors said as the OBJ's: "OBJ:mtllib: material library LIB: ...".
MaterialOverrides read_mtl_for(const std::string& obj_path, const std::string& library);
MaterialOverrides parse_mtl(const std::string& text, const std::string& name);

}  // namespace meshlit
