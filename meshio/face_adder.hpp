#pragma once
// Internal to meshio: OpenMesh's add_face, one face at a time, without its searches about a
// vertex. Mesh::add_face finds each of a face's edges by walking the outgoing halfedges of the
// edge's first corner (find_halfedge), so a vertex that k faces share costs O(k) for each of
// them: 40000 triangles meeting only at one vertex (a bowtie) took 7.8 s to load, 80000 over
// 20 s. FaceAdder finds edges without that walk (below) and otherwise does what add_face does,
// step for step: the same checks in the same order, the same edges made in
// the same order, the same next links and the same vertex halfedges, so that the mesh it leaves
// is add_face's array for array (tests/bulk_build_test.cpp compares the two on random lists of
// faces that OpenMesh refuses and takes in every way). Only OpenMesh's message for a refused
// face is not printed.
//
// An edge is found as add_face finds it, by turning about one of its ends, where that end has
// at most `walk_limit` edges (every vertex of an ordinary mesh: its neighbours are near in
// memory, where a table of every edge is a cache miss per look-up: that made a 1M-triangle list
// read in 870-1010 ms against add_face's 660-960); between two vertices with more, in a table of
// the edges at such vertices (an edge is tabled once an end of it is past the limit).
//
// What still walks about a vertex is what add_face walks only where a face joins two edges
// that are already there (closing a fan, or relinking a patch between them).

#include <cstdint>
#include <utility>
#include <vector>

#include "meshio/mesh.hpp"

namespace meshlit::detail {

class FaceAdder {
 public:
  // `mesh` may already have faces; its edges are counted once here. From then on, faces and
  // edges are added to it only through this object (its vertices may still be added).
  // `walk_limit`: see above (tests set 0, to look every edge up in the table).
  static constexpr std::uint32_t kWalkLimit = 32;
  explicit FaceAdder(Mesh& mesh, std::uint32_t walk_limit = kWalkLimit);

  // Mesh::find_halfedge: the halfedge from `from` to `to`, or an invalid handle; at most
  // walk_limit steps.
  Mesh::HalfedgeHandle find_halfedge(Mesh::VertexHandle from, Mesh::VertexHandle to) const;

  // Mesh::add_face: the new face, or an invalid handle with the mesh unchanged where OpenMesh
  // refuses it (a complex vertex or edge, or a patch it cannot relink). At least three
  // corners, no vertex twice (as add_face asserts).
  Mesh::FaceHandle add_face(const Mesh::VertexHandle* corners, std::size_t n);

 private:
  static std::uint64_t key(int a, int b) {  // a < b
    return (std::uint64_t(std::uint32_t(a)) << 32) | std::uint32_t(b);
  }
  // Turning about `from` (OpenMesh's find_halfedge), or in the table.
  Mesh::HalfedgeHandle walk(Mesh::VertexHandle from, Mesh::VertexHandle to) const;
  void insert_edge(Mesh::HalfedgeHandle h);  // unless already there
  void count_edge(Mesh::HalfedgeHandle h);   // at both ends; a vertex past the limit is tabled
  void table_crossed();  // the edges about each vertex of crossed_, which it then empties
  void grow();

  Mesh& m_;
  const std::uint32_t walk_limit_;
  std::vector<std::uint32_t> edges_at_;  // per vertex (grows with the mesh's vertices)
  std::vector<Mesh::VertexHandle> crossed_;  // past the limit in this add_face: tabled at its end
  // Open addressing, linear probing, a power of two slots at most half full: each edge at a
  // vertex past the limit once, under its two ends in increasing order, with the halfedge from
  // the lower to the higher. kEmpty never names an edge (its two ends would be the same).
  static constexpr std::uint64_t kEmpty = ~std::uint64_t(0);
  std::vector<std::uint64_t> keys_;
  std::vector<int> halfedges_;
  std::size_t used_ = 0;
  int shift_ = 64;

  struct Side {
    Mesh::HalfedgeHandle halfedge;
    bool is_new = false, needs_adjust = false;
  };
  std::vector<Side> side_;
  std::vector<std::pair<Mesh::HalfedgeHandle, Mesh::HalfedgeHandle>> links_;
};

}  // namespace meshlit::detail
