#pragma once
// Internal to meshio: OpenMesh's .om format, read by meshlit itself (om_format.cpp).
//
// OpenMesh 9.0's own reader trusts every count, size and index in the file: on corrupt files it
// allocated gigabytes, read and wrote out of bounds (ImporterT::set_next wrote after free) and
// handed back faces whose halfedge cycles never close. This reader takes what OpenMesh writes
// (format versions up to 2.2): the header, every chunk header, vertex positions (float or
// double), the halfedge topology of 2.x files and the face index lists of 1.x files. Other
// chunks (normals, colours, texture coordinates, status, custom properties) are checked
// against the bytes left and skipped. Every size is checked against the bytes left before
// anything is allocated, every index against the header's counts, and every face's halfedge
// cycle is walked to its close within the file's halfedges. The faces then go through
// MeshBuilder, under the same face rules (and report) as every other format.

#include <string>

#include "meshio/builder.hpp"

namespace meshlit::detail {

// Reads the .om file `bytes` into `b` (b.path() names the file in errors) and calls
// b.finish(). InputError for anything the file's structure does not back up.
void read_om_bytes(const std::string& bytes, MeshBuilder& b);

}  // namespace meshlit::detail
