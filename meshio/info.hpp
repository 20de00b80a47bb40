#pragma once
// What a person inspecting a mesh wants to know about it (meshlit-info prints it).
// Everything is counted on the file's topology: an edge is a pair of the file's vertices and
// a fan is made of the faces that name a file vertex, so the vertices the loader copied for
// faces OpenMesh refused (LoadedMesh::file_vertex) hide nothing and add nothing.

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "meshio/mesh.hpp"

namespace meshlit {

// One connected component: faces joined through shared file edges (any winding, any number
// of faces on the edge). Measures as in MeshInfo (docs/inspection.md).
struct ComponentInfo {
  std::size_t first_face = 0;       // the file's index of its first face (components are in
                                    // the order of their first faces)
  std::size_t faces = 0;
  std::size_t vertices = 0;         // file vertices its faces use
  std::size_t edges = 0;
  std::size_t boundary_edges = 0;
  std::size_t boundary_loops = 0;
  std::size_t non_manifold_edges = 0;
  std::size_t flipped_edges = 0;
  double area = 0;
  // Signed, positive when the faces wind counter-clockwise seen from outside; only when
  // every edge is traversed as often in one direction as in the other (closed and
  // consistently wound), else empty.
  std::optional<double> volume;
  bool closed() const { return boundary_edges == 0; }
  bool winding_consistent() const { return flipped_edges == 0; }
  long long euler_characteristic() const {
    return (long long)vertices - (long long)edges + (long long)faces;
  }
};

struct MeshInfo {
  std::size_t vertices = 0;                          // in the file
  std::size_t faces = 0;                             // kept from the file
  std::size_t edges = 0;                             // distinct undirected edges
  std::size_t corners = 0;                           // sum of the faces' sizes
  std::map<std::size_t, std::size_t> polygon_sizes;  // vertex count -> faces
  Vec3d bounds_min{0}, bounds_max{0};
  std::size_t boundary_edges = 0;      // used by one face
  std::size_t non_manifold_edges = 0;  // used by three faces or more
  std::size_t flipped_edges = 0;       // used by two faces in the same direction
  // Whose corners form more than one fan, corners being joined where their faces share an
  // edge at the vertex (whatever the winding, and however many faces share it): a bowtie. A
  // vertex on a non-manifold edge is counted there, not here, unless it also has another fan.
  std::size_t non_manifold_vertices = 0;
  std::size_t isolated_vertices = 0;      // in no face
  std::size_t degenerate_faces = 0;       // zero area (Newell's N is the zero vector)
  long long first_degenerate_face = -1;   // the file's face index
  // Newell against the cross product over non-degenerate faces.
  double max_newell_cross_degrees = 0;
  long long max_newell_cross_face = -1;  // the file's face index; -1 when all agree exactly
  std::size_t faces_over_1_degree = 0;
  // Measures (docs/inspection.md gives the exact definitions and degenerate cases).
  std::size_t used_vertices = 0;  // file vertices some face uses (vertices - isolated)
  std::vector<ComponentInfo> components;
  std::size_t boundary_loops = 0;  // boundary edges chained through the vertices' fans
  double area = 0;                 // sum of |Newell N| / 2 over the faces
  std::optional<double> volume;    // sum over components; empty unless each one has a volume
  long long euler_characteristic() const {
    return (long long)used_vertices - (long long)edges + (long long)faces;
  }
  // Only for a closed, manifold (no non-manifold edge or vertex), consistently wound mesh:
  // the sum over components of (2 - chi_c) / 2.
  std::optional<long long> genus;
  bool winding_consistent() const { return flipped_edges == 0; }
  // Closed: no boundary edge, every edge of the file has two faces or more. This is topology
  // only: a closed surface wound inconsistently (flipped edges) is still closed, it just has
  // no consistent inside and outside (see winding_consistent).
  bool closed() const { return faces > 0 && boundary_edges == 0; }
};

MeshInfo mesh_info(const LoadedMesh& m);

// The same topology element by element, for the overlays that draw it (lighting/overlays.hpp),
// by mesh_info's rules: edges are pairs of file vertices (the loader's copies are the vertex
// they copy), file vertex i is mesh vertex i.
struct MeshTopology {
  using Edge = std::pair<std::uint32_t, std::uint32_t>;  // (lower, higher) file vertex
  std::vector<Edge> boundary_edges;                      // one face
  std::vector<std::uint32_t> boundary_loop;              // per boundary edge, from 0
  std::size_t boundary_loops = 0;
  std::vector<Edge> non_manifold_edges;                  // three faces or more
  std::vector<Edge> flipped_edges;  // two faces running the same way (MeshInfo::flipped_edges)
  std::vector<std::uint32_t> non_manifold_vertices;      // more than one fan
  // Mesh faces whose winding disagrees with their component's: those --orient would reverse
  // (orient.hpp: closed components outward, open ones by the larger area).
  std::vector<std::uint32_t> flipped_faces;
  std::vector<std::uint32_t> face_component;  // per mesh face, in order of first faces
  std::size_t components = 0;
};
MeshTopology mesh_topology(const LoadedMesh& m);

// Where a face of the mesh and one of its vertices are in the file, for the app's pixel probe:
// the indices the file gives them (0-based, in the file's order, whatever the loader dropped
// or copied) and their 1-based lines, 0 when the format has no lines (LoadedMesh::face_line).
struct FilePlace {
  std::uint32_t face = 0;    // LoadedMesh::file_face of the mesh face
  std::uint32_t vertex = 0;  // LoadedMesh::file_vertex of the mesh vertex
  std::uint32_t face_line = 0, vertex_line = 0;
};
// `mesh_face` and `mesh_vertex` index m.mesh's faces and vertices.
FilePlace file_place(const LoadedMesh& m, std::size_t mesh_face, std::size_t mesh_vertex);
// Why the file has no lines to name ("binary PLY", "binary STL", ...), "" when it has them.
std::string why_no_lines(const LoadedMesh& m);

}  // namespace meshlit
