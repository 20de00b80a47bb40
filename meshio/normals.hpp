#pragma once
// Face and vertex normals on flat arrays taken from the mesh once (FaceTable).
//
// Definitions (`docs/scene-format.md`, `normals`):
//   Newell  N = sum over the polygon's edges of p_i x p_(i+1) (twice the vector area; for a
//           non-planar polygon the normal of its best-fit plane). Evaluated as the sum of the
//           fan triangles (p0, p_i, p_(i+1)), each from its two shortest edges, in coordinates
//           relative to the face and divided by the face's extent: exact in real arithmetic,
//           and accurate for slivers and meshes far from the origin.
//   cross   N = (p1 - p0) x (p2 - p0), the face's first three vertices (same evaluation).
//   Both follow the right-hand rule: counter-clockwise seen from outside points outward.
//   Face normal = N / |N|; a face with N = 0 (zero area) has the zero vector as its normal.
//
// Vertex normals average the unit face normals n_f around each vertex of the FILE: every face
// that names it, whatever the loader did to fit the face into OpenMesh (a copy made for a
// refused face, LoadedMesh::file_vertex, is the same vertex; see FaceTable::file_vertex). They
// are weighted by
//   uniform  1;   area  the face's area |N_newell| / 2 (the whole polygon, for both methods);
//   angle    the face's interior corner angle at the vertex, atan2(|e1 x e2|, e1 . e2), taken
//            as 2 pi minus that at a reflex corner (e1 x e2 against the face normal);
//   max      Nelson Max (1999): the corner adds (e1 x e2) / (|e1|^2 |e2|^2) itself, with
//            e1 = p_next - p, e2 = p_prev - p (a zero-length edge adds nothing).
// and are normalized. A vertex whose weighted sum is zero or cancels (|sum| <= 64 eps sum|w|,
// e.g. a folded sheet) takes the unit normal of its heaviest incident face (by area under area
// weights, else the first); so does one whose every corner has weight 0 on a face that has a
// normal (angle or Max weights: a zero-length edge, an angle that rounds to 0, a straight
// corner under Max), which would otherwise have been lit as if it had no normal. A vertex
// with no face of non-zero normal (isolated, or only degenerate faces) gets the zero vector.
// No NaN or infinity is ever produced: every output is a unit vector or exactly zero.
//
// Without creases a copy of a file vertex gets exactly that vertex's normal (the same bits).
//
// Creases: with crease_angle_degrees < 180, two faces sharing an edge whose normals differ by
// more than that angle do not share normals along it; each file vertex gets one normal per
// group of its corners, two corners being in one group where their faces share an edge at
// that vertex (in the file's topology: an edge is a pair of file vertices, so copies, a third
// face on an edge and faces wound the other way all count) whose faces' normals differ by at
// most the angle (a degenerate face joins its neighbours). A bowtie vertex gets one normal per
// fan, even where the fans are coplanar. The normals are then per "slot": corner_slot maps
// every face corner to one, and a copy and its original share a slot where their corners are
// joined across a smooth edge of the file.
//
// Precision: the per-face arithmetic (edges, cross products, angles, weights) is always done
// in double; T = float or double is the precision of the accumulation and of the results.
// A thin triangle (height h, length L) still loses about log10(L/h) digits in double: every
// pair of its edges is nearly (anti)parallel, and only an exact cross product (a fused
// multiply-add, which Debian's x86-64 baseline lacks) would keep them.

#include <cstdint>
#include <vector>

#include "meshio/mesh.hpp"

namespace meshlit {

enum class FaceNormalMethod { newell, cross };
enum class VertexWeighting { uniform, area, angle, max };

const char* to_string(FaceNormalMethod m);
const char* to_string(VertexWeighting w);
// Parse "newell"/"cross" and "uniform"/"area"/"angle"/"max"; false if unknown.
bool parse(const std::string& s, FaceNormalMethod& m);
bool parse(const std::string& s, VertexWeighting& w);

constexpr std::uint32_t kNoCorner = 0xffffffffu;

// What both forms of the table (FaceTable, FaceTableView) answer from their arrays.
template <class Table>
struct TableCounts {
  std::size_t face_count() const {
    return self().face_start.empty() ? 0 : self().face_start.size() - 1;
  }
  std::size_t vertex_count() const { return self().points.size(); }
  std::size_t file_vertex_count() const {
    return self().file_vertex.empty() ? self().points.size() : self().file_vertices;
  }
  std::uint32_t file_vertex_of(std::uint32_t v) const {
    return self().file_vertex.empty() ? v : self().file_vertex[v];
  }

 private:
  const Table& self() const { return static_cast<const Table&>(*this); }
};

// The mesh as flat arrays: face f's corners are face_start[f] .. face_start[f+1]-1, in the
// face's vertex order (the file's order). Built once per mesh; the renderer reads the reader's
// record through a FaceTableView instead where it can (recorded_face_table).
struct FaceTable : TableCounts<FaceTable> {
  std::vector<Vec3d> points;                 // per mesh vertex
  std::vector<std::uint32_t> face_start;     // n_faces + 1 entries
  std::vector<std::uint32_t> corner_vertex;  // per corner
  // Only when built with_adjacency: for the edge from corner c to the next corner of its face,
  // the corner of the neighbouring face at c's vertex; kNoCorner on a boundary.
  std::vector<std::uint32_t> corner_across;
  double extent = 1;  // largest |coordinate difference| over the mesh; a scale, never 0
  // Only for a mesh with copies of the file's vertices (built from a LoadedMesh): the file's
  // index of every mesh vertex (LoadedMesh::file_vertex; mesh vertex i < file_vertices is
  // the file's vertex i). Empty when every mesh vertex is the file's own: the identity, the
  // common case, which costs nothing. Normals follow the file's vertices through it, and the
  // crease test uses the file's edges (corner_across is the mesh's, and is not used then).
  std::vector<std::uint32_t> file_vertex;
  std::size_t file_vertices = 0;  // with file_vertex only
};

// A read-only view of a table's arrays, held elsewhere (a FaceTable, or the record a reader
// keeps in a LoadedMesh): what the normals read. Valid while those arrays live unchanged.
template <class T>
struct ArrayView {
  const T* ptr = nullptr;
  std::size_t count = 0;
  ArrayView() = default;
  ArrayView(const T* p, std::size_t n) : ptr(p), count(n) {}
  ArrayView(const std::vector<T>& v) : ptr(v.data()), count(v.size()) {}  // NOLINT: implicit
  const T& operator[](std::size_t i) const { return ptr[i]; }
  std::size_t size() const { return count; }
  bool empty() const { return count == 0; }
  const T* data() const { return ptr; }
  const T* begin() const { return ptr; }
  const T* end() const { return ptr + count; }
  const T& back() const { return ptr[count - 1]; }
};

// FaceTable's fields, as views: the same names and meanings.
struct FaceTableView : TableCounts<FaceTableView> {
  ArrayView<Vec3d> points;
  ArrayView<std::uint32_t> face_start, corner_vertex, corner_across, file_vertex;
  double extent = 1;
  std::size_t file_vertices = 0;

  FaceTableView() = default;
  FaceTableView(const FaceTable& t)  // NOLINT: implicit, every FaceTable is one
      : points(t.points),
        face_start(t.face_start),
        corner_vertex(t.corner_vertex),
        corner_across(t.corner_across),
        file_vertex(t.file_vertex),
        extent(t.extent),
        file_vertices(t.file_vertices) {}
  // Not of a temporary: the view would outlive its arrays (`FaceTableView v = face_table(m);`).
  FaceTableView(FaceTable&&) = delete;
};

// The table of a bare mesh: every vertex is taken for a vertex of its own (no copies).
FaceTable face_table(const Mesh& mesh, bool with_adjacency = false);
// The table of a mesh read from a file: as above, plus FaceTable::file_vertex where the loader
// made copies, so that normals follow the file's vertices. Use this one for a LoadedMesh.
FaceTable face_table(const LoadedMesh& mesh, bool with_adjacency = false);
// The same table without a copy: a view of the mesh's points and of the faces' record its
// reader kept (LoadedMesh::face_start, corner_vertex, file_vertex), where there is one; false
// where there is none (a mesh not made by a reader, or one changed since) and `out` is left
// as it was. No adjacency: creases need face_table(mesh, true). Valid while `mesh` lives
// unchanged.
bool recorded_face_table(const LoadedMesh& mesh, FaceTableView& out);

struct NormalOptions {
  FaceNormalMethod face = FaceNormalMethod::newell;
  VertexWeighting weighting = VertexWeighting::uniform;
  double crease_angle_degrees = 180;  // 0..180; 180 never splits
  // 1 or 2 (more is taken as 2). Two threads split the faces in halves; sums then round in
  // another order, so results can differ from one thread's in the last bits. Creases: 1.
  int threads = 1;
  // Whether Normals::face is filled. The vertex normals are the same either way; false saves
  // a write per face where only the vertex normals are used (Gouraud and Phong shading), and
  // leaves Normals::face empty.
  bool face_normals = true;
};

template <class T>
struct Normals {
  using Vec = OpenMesh::VectorT<T, 3>;
  std::vector<Vec> face;    // per face, unit or zero
  // Per slot. Without creases one per mesh vertex (slot = vertex), a copy of a file vertex
  // holding that vertex's normal.
  std::vector<Vec> vertex;
  // With creases only (else empty): slot of each corner, and a mesh vertex of each slot. A
  // slot is one group of the corners of one file vertex (its copies' corners included).
  // Slots 0..F-1 (F = FaceTable::file_vertex_count(), n_vertices without copies) are each file
  // vertex's first group, so vertices keep the file's order, and slot_vertex[s] = s there;
  // the other groups of crease-split vertices follow, slot_vertex naming their file vertex
  // (mesh vertex f < F is the file's vertex f, at the same position as its copies).
  std::vector<std::uint32_t> corner_slot;
  std::vector<std::uint32_t> slot_vertex;

  std::size_t slot_of_corner(const FaceTableView& t, std::size_t c) const {
    return corner_slot.empty() ? t.corner_vertex[c] : corner_slot[c];
  }
};

// Face normals only (what flat shading needs), rounded to T.
template <class T>
void compute_face_normals(const FaceTableView& table, FaceNormalMethod method,
                          std::vector<typename Normals<T>::Vec>& out);

// Face and vertex normals. Creases need a table built with_adjacency (asserted).
template <class T>
void compute_normals(const FaceTableView& table, const NormalOptions& options, Normals<T>& out);

// Single-polygon forms, for tests and tools: the unnormalized N of the definitions above for
// points p[0..n-1], returned divided by s^2 where s is the polygon's extent (so it neither
// overflows nor underflows), and the unit normal (zero if degenerate).
Vec3d newell_normal(const Vec3d* p, std::size_t n);
Vec3d cross_normal(const Vec3d* p, std::size_t n);
Vec3d unit_or_zero(const Vec3d& v);

// Angle between two directions in radians, by atan2 (accurate near 0 and pi); 0 if either is
// zero.
double angle_between(const Vec3d& a, const Vec3d& b);

}  // namespace meshlit
