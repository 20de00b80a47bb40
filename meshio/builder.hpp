#pragma once
// Internal to meshio: turns the vertices and faces a parser found into a LoadedMesh,
// applying (and reporting) the face rules stated in read.hpp.

#include <cstdint>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include "meshio/errors.hpp"
#include "meshio/mesh.hpp"

namespace meshlit::detail {

// Where in the file something is, for messages: "line 12" in text formats, else "face 3"
// or "vertex 7" (0-based indices in the file's order).
struct Place {
  std::size_t line = 0;   // 1-based; 0 when the format has no lines
  std::size_t index = 0;  // used when line is 0
  const char* element = "face";
  std::string str() const;
};

class MeshBuilder {
 public:
  MeshBuilder(LoadedMesh& out, std::string path);
  void reserve(std::size_t vertices, std::size_t faces);

  // Throws InputError at `place` if a coordinate is not finite. A `place.line` is recorded
  // as the vertex's line (LoadedMesh::vertex_line), add_face's as the face's.
  void add_vertex(double x, double y, double z, const Place& place);

  // `indices` are 0-based file vertex indices, checked against the vertices added so far.
  // `normals` is null or one normal per index.
  void add_face(const std::uint32_t* indices, std::size_t n, const Place& place,
                const Vec3d* normals = nullptr);

  // A face index the parser found out of range (negative, or past the vertex count): the
  // count read so far, or, where faces come before the vertices (PLY), the declared one.
  [[noreturn]] void bad_index(long long index, const Place& place) const;
  [[noreturn]] void bad_index(long long index, const Place& place, std::size_t vertex_count) const;

  // Checks that faces were kept, joins them into the mesh (add_face only records them: every
  // face is added here, at once where the list is clean, bulk_build.hpp, else one by one with
  // vertex copies where OpenMesh refuses a face), and drops file normals unless every corner
  // had one. Copies therefore come after all the file's vertices, whatever order a parser
  // adds vertices and faces in.
  void finish();

  std::size_t vertex_count() const { return out_.mesh.n_vertices(); }
  // How the file counts vertices (OBJ from 1), for the vertex numbers in messages.
  void set_index_base(int base) { index_base_ = base; }
  const std::string& path() const { return path_; }
  // A face given to add_face without normals though some of its corners had one in the file
  // (OBJ's "f 1//1 2 3//3"): the file's normals are then dropped as "not every face corner
  // has one", not as if the file had none.
  void some_corners_had_normals() { some_corners_have_normals_ = true; }
  // A note for the report, in the file's order: after the faces added so far.
  void note(const std::string& message);
  LoadReport& report() { return out_.report; }
  LoadedMesh& loaded() { return out_; }

 private:
  LoadedMesh& out_;
  std::string path_;
  bool all_corners_have_normals_ = true;
  bool some_corners_have_normals_ = false;
  bool normal_not_finite_ = false;
  int index_base_ = 0;
  std::vector<std::uint32_t> idx_;
  std::vector<Vec3d> nrm_;
  std::vector<Mesh::VertexHandle> handles_;
  struct Copies {
    std::vector<Mesh::VertexHandle> list;  // in the order they were made
    std::size_t closed = 0;                // list[0 .. closed) have closed fans
  };
  std::unordered_map<std::uint32_t, Copies> copies_;  // by file index
  // The file vertex idx_ names twice that comes first in idx_'s order, or -1; linear.
  long long first_repeated_vertex();
  void note_at(std::size_t file_face, std::string message);
  std::string where(std::size_t file_face, std::size_t line) const;
  void connect();
  std::vector<std::pair<std::size_t, std::string>> notes_;  // (file face, note), file order
  std::size_t notes_not_kept_ = 0;
  void new_pass();
  std::vector<std::uint32_t> seen_;  // per file vertex: the pass that last met it
  std::size_t reserved_vertices_ = 0, reserved_faces_ = 0;  // as reserve() was told
  std::uint32_t pass_ = 0;
};

}  // namespace meshlit::detail
