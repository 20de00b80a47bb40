#pragma once
// Writing a mesh, with or without normals, chosen by the output's extension. A written mesh
// has the file's topology: the file's vertices, in the file's order (the loader's copies of a
// vertex, LoadedMesh::file_vertex, are written as that vertex), and its faces on them, so a
// mesh whose faces OpenMesh refused reads back with the file's vertex count and face indices.
// The one exception is PLY with normals and creases (crease_angle < 180), which holds one
// normal per vertex: a vertex the creases split is written once per group of its corners,
// the extra ones appended after the file's vertices in the order of the normal slots
// (normals.hpp). OBJ carries a normal per corner, so it keeps the file's vertices even then.
//   .obj  `v x y z` at full precision (%.17g), the file's vertices only; `vn` to 9 significant
//         digits, one per file vertex and one per extra group; faces `f v//vn` per corner (so
//         creases survive); without normals `f v`.
//   .ply  binary little-endian: double x y z, float nx ny nz; crease-split vertices as above.
//   .off  ASCII, %.17g, no normals: exactly the file's vertices and faces.
//   .stl  binary, float (STL has no other), each polygon as its fan (no shared vertices).
//   .om   OpenMesh's writer (no normals): OpenMesh's own structure, which cannot hold the faces
//         it refused on the file's vertices, so the loader's copies stay separate vertices.
// Normals must come from a table built with face_table(const LoadedMesh&, ...), else
// std::invalid_argument (a programming error, not bad input).
// The output is written whole or not at all, through AtomicFile (atomic_file.hpp): a device,
// FIFO, socket or directory is refused, a symlink written through, every write checked.
// An unknown extension is InputError; an output that cannot be written is OutputError, both
// naming the output.

#include <string>

#include "meshio/mesh.hpp"
#include "meshio/normals.hpp"

namespace meshlit {

// `normals` may be null; when given, its vertex normals are written (the face normals for
// STL facets), and its corner slots decide which corners share a normal.
void write_mesh_file(const std::string& path, const LoadedMesh& mesh, const FaceTable& table,
                     const Normals<double>* normals);

// A LoadedMesh around a mesh built in memory (identity vertex and face maps).
LoadedMesh as_loaded(Mesh mesh, std::string name);

}  // namespace meshlit
