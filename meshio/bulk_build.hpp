#pragma once
// Internal to meshio: a mesh's half-edge connectivity built from its face list in a few
// linear passes over flat arrays, in place of OpenMesh's add_face called once per face (which
// searches each corner's fan for its edges, and is most of the time a large file takes to
// load: about 160 ms of a 1M-triangle PLY's 300).
//
// Only for a *clean* face list:
//  - every edge (unordered pair of consecutive corners) has one or two faces, and where two,
//    they run along it in opposite directions;
//  - the faces at each vertex form one fan: a closed disc, or one open fan with one gap.
// For such a list add_face never refuses a face, and the mesh it leaves is a function of the
// list alone, which build_connectivity makes directly:
//  - edges numbered in the order the faces first use them (face by face, corner by corner),
//    edge e's halfedge 2e running the way that first face runs along it;
//  - face f's halfedge the one from its last corner to its first (add_face's choice);
//  - next and prev inside each face, and along the boundary, each vertex's one gap linked
//    through;
//  - each vertex's halfedge: the one leaving it along the boundary where it has a gap, else the
//    one leaving it in the last face (in the list's order) that uses it, which is where
//    add_face leaves it when that face closes the fan; an unused vertex keeps none.
// tests/bulk_build_test.cpp checks every array against add_face's on open, closed and
// polygon meshes, in shuffled face orders, and that each kind of unclean list is refused.

#include <cstdint>
#include <vector>

#include "meshio/mesh.hpp"

namespace meshlit::detail {

// `mesh` holds vertices and nothing else. Face f's corners are
// corner_vertex[face_start[f]] .. [face_start[f+1] - 1]: vertex indices below
// mesh.n_vertices(), at least three per face, no vertex twice in a face (caller's
// precondition, asserted). Returns true with the faces added, or false with `mesh`
// unchanged when the list is not clean (the caller then adds the faces one by one).
bool build_connectivity(Mesh& mesh, const std::vector<std::uint32_t>& face_start,
                        const std::vector<std::uint32_t>& corner_vertex);

}  // namespace meshlit::detail
