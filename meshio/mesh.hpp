#pragma once
// The mesh every part of meshlit works on, and what loading a file says about it.

#include <cstdint>
#include <string>
#include <vector>

#include <OpenMesh/Core/Mesh/PolyMesh_ArrayKernelT.hh>

namespace meshlit {

// Double-precision points: a mesh 1e6 from the origin keeps its slivers. OpenMesh's own
// normal and colour attributes are not used; normals live in flat arrays (normals.hpp).
struct MeshTraits : OpenMesh::DefaultTraits {
  using Point = OpenMesh::Vec3d;
  using Normal = OpenMesh::Vec3d;
};
using Mesh = OpenMesh::PolyMesh_ArrayKernelT<MeshTraits>;
using Vec3d = OpenMesh::Vec3d;
using Vec3f = OpenMesh::Vec3f;

// What the loader changed to fit the file into a manifold polygon mesh. Every change is
// counted and each one is also described in `messages` (file place and what was done).
struct LoadReport {
  std::size_t faces_in_file = 0;
  std::size_t faces_dropped = 0;             // fewer than 3 distinct vertices, or a vertex twice
  std::size_t faces_with_repeats_fixed = 0;  // consecutive repeated index removed, face kept
  std::size_t faces_split_off = 0;           // refused by OpenMesh (complex edge or vertex),
                                             // kept with vertices of their own
  std::size_t vertices_duplicated = 0;       // vertices added for those faces
  std::size_t triangle_strips_split = 0;     // VTK strips turned into triangles
  // Only with --orient (orient.hpp): faces whose winding was reversed, the components of the
  // flood fill (faces joined across two-face edges) holding them, and the non-manifold edges
  // (three faces or more) that stopped the fill.
  std::size_t faces_flipped = 0;
  std::size_t components_flipped = 0;
  std::size_t orient_stopping_edges = 0;
  std::vector<std::string> messages;         // one line each, at most kMaxMessages
  static constexpr std::size_t kMaxMessages = 100;
  std::size_t messages_suppressed = 0;
  bool changed() const {
    return faces_dropped || faces_with_repeats_fixed || faces_split_off || triangle_strips_split ||
           faces_flipped;
  }
};

// A mesh as read from a file. It does not move: OpenMesh's mesh has no move constructor, so a
// "move" copies it. Keep one where it is made (`new LoadedMesh(read_mesh_file(path))` builds in
// place from the returned value; make_unique and make_shared would copy it).
// Mesh vertex i < file_vertex_count is the file's vertex i; the
// vertices after them are copies made for faces OpenMesh refused, and `file_vertex` maps every
// mesh vertex back to the file's index, which is the identity a user sees.
struct LoadedMesh {
  Mesh mesh;
  std::string path;
  std::string format;            // "obj", "off", "ply-ascii", "ply-binary-le", ...
  std::string material_library;  // OBJ: the first mtllib, as written (relative to the OBJ)
  std::size_t file_vertex_count = 0;
  std::vector<std::uint32_t> file_vertex;  // per mesh vertex
  std::vector<std::uint32_t> file_face;    // per mesh face: its index among the file's faces
  // Where the file writes each of its faces and vertices, so that a person can go to it: the
  // 1-based line, indexed by FILE face (the values file_face holds, and also the faces the
  // loader dropped) and by FILE vertex (file_vertex's values; a copy has its original's line).
  // A face's line is that of its OBJ `f`, its OFF or ASCII PLY row, or its ASCII STL
  // `facet`; a vertex's that of its `v` or row, or for STL (whose corners are welded into
  // vertices) that of the first `vertex` at its place. Both are empty, together, when the
  // format has no lines: binary PLY and STL, .om, .vtp, legacy .vtk (read by VTK) and meshes
  // made in memory. A line past 2^32 - 1 (never in a file under the 2 GiB read limit) is
  // saturated there.
  std::vector<std::uint32_t> face_line;
  std::vector<std::uint32_t> vertex_line;
  // The mesh's faces as the reader added them, for face_table(LoadedMesh) to take instead of
  // walking OpenMesh's half-edges again: face f's corners are corner_vertex[face_start[f]]
  // .. [face_start[f+1] - 1], mesh vertex indices (copies included) in the face's order.
  // Filled by every reader; empty for a LoadedMesh made otherwise (as_loaded), and then the
  // table walks the mesh. Whoever changes `mesh` after reading must clear both.
  std::vector<std::uint32_t> face_start;
  std::vector<std::uint32_t> corner_vertex;
  // Normals stored in the file, if every kept face corner has one: one per face corner, in the
  // order of the mesh's faces and of each face's vertices (as face_table() lists corners).
  std::vector<Vec3d> file_corner_normals;
  // Why file_corner_normals is empty though the file has normals ("not every face corner has
  // one in it", "a stored normal is not finite"); empty when the file has none. So that a
  // scene asking for the file's normals is refused for what it is, not as "it has none".
  std::string file_normals_unusable;
  LoadReport report;
};

}  // namespace meshlit
