#pragma once
// --orient: make every component's winding coherent (docs/inspection.md).
//
// On the file's faces (pairs of file vertices make the edges, whatever copies the loader made):
//   1. flood fill from the lowest-numbered face not yet reached, across manifold edges only
//      (exactly two faces on the edge): a neighbour is flipped when it traverses the shared
//      edge in the same direction. An edge of three faces or more stops the fill (and is
//      reported); the faces reached form one component of the fill.
//   2. a component of the fill that is closed (every edge of its faces has two faces, and the
//      fill left no edge flipped) is then turned outward: all its faces are flipped when its
//      signed volume (fan triangles about its centroid) is negative;
//   3. any other (open, bounded by non-manifold edges, or not orientable like a Moebius
//      strip) keeps the orientation held by the larger area: all its faces are flipped when
//      the faces the fill flipped have more area than those it kept (ties keep the first
//      face's winding). A zero-volume closed component follows this rule too.
// A face is flipped by reversing its vertices after the first: a b c d becomes a d c b.

#include <cstdint>
#include <vector>

#include "meshio/mesh.hpp"

namespace meshlit {

struct OrientResult {
  std::vector<char> flip;          // per face: 1 to reverse it
  std::size_t faces_flipped = 0;
  std::size_t components = 0;          // of the fill
  std::size_t components_flipped = 0;  // holding a flipped face
  // Non-manifold edges that stopped the fill, as (lower, higher) file vertex.
  std::vector<std::pair<std::uint32_t, std::uint32_t>> stopping_edges;
  // Two-face edges still traversed the same way by both faces (a non-orientable component).
  std::size_t edges_left_flipped = 0;
};

// Faces as corner lists on the file's vertices: face f is corner_vertex[face_start[f] ..
// face_start[f + 1]), each index into `points`.
OrientResult orient_faces(const std::vector<Vec3d>& points,
                          const std::vector<std::uint32_t>& face_start,
                          const std::vector<std::uint32_t>& corner_vertex);

// Orients a loaded mesh in place: when a face is flipped, the mesh is built again from the
// file's vertices and the oriented faces by the loader's rules (MeshBuilder), so a mesh
// whose only fault was its winding needs no vertex copies any more. The file's corner normals
// follow their corners. The report keeps what loading found (faces dropped, repeats), counts
// the copies again, adds faces_flipped, components_flipped, orient_stopping_edges and one
// message line each for the flips, every stopping edge and a non-orientable component.
void orient_mesh(LoadedMesh& m);

}  // namespace meshlit
