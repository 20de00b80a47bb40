#pragma once
// What meshlit-info finds in a mesh, kind by kind, with every instance located: the rows of
// the app's Diagnostics panel. A row's count is meshlit-info's figure for it (info.hpp), so
// the panel and the command line cannot disagree; its instances are what the row's count
// counts, in the file's order, each with what to frame and what to draw over it.
//
// Kinds, in the panel's order (docs/inspection.md):
//   boundary loops         a hole or open border: instance = one loop, its edges drawn
//   non-manifold edges     three faces or more: instance = the edge
//   non-manifold vertices  more than one fan: instance = the vertex
//   flipped edges          two faces running the same way: instance = the edge
//   degenerate faces       zero area (Newell's N is the zero vector): the face's edges
//   Newell/cross over 1°   the face's edges
//   isolated vertices      in no face: the vertex
//   faces on copied vertices  faces the loader kept on vertices of their own
//   components             faces joined through shared edges: a box around each
// Geometry is in the mesh's coordinates (before the scene's transform); vertices are the
// file's (file vertex i is mesh vertex i). A kind lists at most kMaxInstances instances;
// its count stays exact.

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "meshio/mesh.hpp"

namespace meshlit {

struct FaultInstance {
  std::string label;  // "edge 3-7 (4 faces)", "face 12", "loop 2 (8 edges)": file indices
  Vec3d lo{0, 0, 0}, hi{0, 0, 0};                               // its bounds: what to frame
  std::vector<std::pair<std::uint32_t, std::uint32_t>> edges;  // file vertex pairs to draw
  std::vector<std::uint32_t> points;                           // file vertices to mark
  bool box = false;                                            // draw the bounds' box
};

struct Diagnostic {
  std::string kind;         // as above
  std::size_t count = 0;    // meshlit-info's figure
  std::string what;         // one line: what it means and what to do about it
  std::vector<FaultInstance> instances;  // count of them, or kMaxInstances
  static constexpr std::size_t kMaxInstances = 100000;
};

std::vector<Diagnostic> diagnose(const LoadedMesh& mesh);
// The kinds diagnose() lists, in its order (for flags that name one).
const std::vector<std::string>& diagnostic_kinds();

}  // namespace meshlit
