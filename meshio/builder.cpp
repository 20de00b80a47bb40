#include "meshio/builder.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>

#include <OpenMesh/Core/System/omstream.hh>

#include "meshio/bulk_build.hpp"
#include "meshio/face_adder.hpp"

namespace meshlit {

namespace detail {

std::string Place::str() const {
  return line ? "line " + std::to_string(line) : element + (" " + std::to_string(index));
}

MeshBuilder::MeshBuilder(LoadedMesh& out, std::string path) : out_(out), path_(std::move(path)) {
  out_.path = path_;
  out_.face_start.assign(1, 0);
  out_.corner_vertex.clear();
}

void MeshBuilder::reserve(std::size_t vertices, std::size_t faces) {
  // About what OpenMesh and meshlit's arrays take per element: refuse a file that cannot fit
  // rather than exhaust the machine part way.
  const double need = 120.0 * double(vertices) + 400.0 * double(faces);
  const std::size_t have = available_memory();
  if (have > 0 && need > 0.8 * double(have))
    throw InputError(path_, "",
                     "holding " + std::to_string(vertices) + " vertices and " +
                         std::to_string(faces) + " faces needs about " +
                         std::to_string(std::size_t(need / (1 << 20))) + " MiB; " +
                         std::to_string(have >> 20) + " MiB are available");
  // A triangle mesh has about 1.5 edges per face; reserving avoids regrowth on big files.
  out_.mesh.reserve(vertices, faces + faces / 2 + 3, faces);
  out_.file_vertex.reserve(vertices);
  out_.file_face.reserve(faces);
  out_.face_start.reserve(faces + 1);
  out_.corner_vertex.reserve(3 * faces);
  reserved_vertices_ = vertices;
  reserved_faces_ = faces;
}

namespace {
// Only text formats give lines (Place::line 0 otherwise): their arrays are reserved when the
// first line comes, so that binary formats pay nothing.
void record_line(std::vector<std::uint32_t>& lines, std::size_t line, std::size_t reserve) {
  if (!line) return;
  if (lines.empty()) lines.reserve(reserve);
  lines.push_back(static_cast<std::uint32_t>(std::min<std::size_t>(line, UINT32_MAX)));
}
}  // namespace

void MeshBuilder::add_vertex(double x, double y, double z, const Place& place) {
  if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(z)) {
    throw InputError(path_, place.str(),
                     "vertex " + std::to_string(out_.mesh.n_vertices()) +
                         " has a coordinate that is not a finite number");
  }
  out_.file_vertex.push_back(static_cast<std::uint32_t>(out_.mesh.n_vertices()));
  record_line(out_.vertex_line, place.line, reserved_vertices_);
  out_.mesh.add_vertex(Vec3d(x, y, z));
  out_.file_vertex_count = out_.mesh.n_vertices();
}

void MeshBuilder::bad_index(long long index, const Place& place) const {
  bad_index(index, place, out_.file_vertex_count);
}

void MeshBuilder::bad_index(long long index, const Place& place, std::size_t vertex_count) const {
  throw InputError(path_, place.str(),
                   "face refers to vertex " + std::to_string(index) + " but the file has " +
                       std::to_string(vertex_count) + " vertices");
}

void MeshBuilder::note(const std::string& message) {
  note_at(out_.report.faces_in_file, message);
}

void MeshBuilder::note_at(std::size_t file_face, std::string message) {
  // Kept in the file's order until finish() merges in what connecting the faces says; the
  // first kMaxMessages are all that can be shown, the rest only counted.
  if (notes_.size() < LoadReport::kMaxMessages)
    notes_.push_back({file_face, std::move(message)});
  else
    ++notes_not_kept_;
}

void MeshBuilder::new_pass() {
  if (seen_.size() < out_.file_vertex_count) seen_.resize(out_.file_vertex_count, 0);
  if (++pass_ == 0) {  // wrapped: no stamp may look like this pass's
    std::fill(seen_.begin(), seen_.end(), 0);
    pass_ = 1;
  }
}

long long MeshBuilder::first_repeated_vertex() {
  // Linear in the face's size (a polygon of a million vertices is one pass, not 10^12
  // comparisons): seen_[v] == pass_ marks v as met in this pass.
  new_pass();
  bool repeated = false;
  for (const std::uint32_t v : idx_) {
    if (seen_[v] == pass_) {
      repeated = true;
      break;
    }
    seen_[v] = pass_;
  }
  if (!repeated) return -1;
  // Which one to name: the earliest in the face's order that appears again later on, found
  // from the end (the vertex a pairwise search names first).
  new_pass();
  long long first = -1;
  for (std::size_t i = idx_.size(); i-- > 0;) {
    if (seen_[idx_[i]] == pass_) first = idx_[i];
    seen_[idx_[i]] = pass_;
  }
  return first;
}

void MeshBuilder::add_face(const std::uint32_t* indices, std::size_t n, const Place& place,
                           const Vec3d* normals) {
  LoadReport& r = out_.report;
  const std::size_t file_face = r.faces_in_file++;
  record_line(out_.face_line, place.line, reserved_faces_);  // a face dropped below keeps it
  // Only formatted when something is reported (this runs once per face).
  auto where = [&] { return this->where(file_face, place.line); };
  for (std::size_t i = 0; i < n; ++i)
    if (indices[i] >= out_.file_vertex_count) bad_index(indices[i], place);

  // Remove consecutive repeats, cyclically (the last index repeating the first included).
  idx_.clear();
  nrm_.clear();
  for (std::size_t i = 0; i < n; ++i) {
    if (!idx_.empty() && idx_.back() == indices[i]) continue;
    idx_.push_back(indices[i]);
    if (normals) nrm_.push_back(normals[i]);
  }
  while (idx_.size() > 1 && idx_.back() == idx_.front()) {
    idx_.pop_back();
    if (normals) nrm_.pop_back();
  }
  const bool repeats_removed = idx_.size() != n;
  if (idx_.size() < 3) {
    ++r.faces_dropped;
    note_at(file_face, where() + " dropped: fewer than 3 distinct vertices");
    return;
  }
  // With consecutive repeats gone (cyclically too), a triangle's three vertices are distinct:
  // each pair is adjacent. Only longer faces need the search.
  if (const long long twice = idx_.size() > 3 ? first_repeated_vertex() : -1; twice >= 0) {
    ++r.faces_dropped;
    note_at(file_face,
            where() + " dropped: vertex " + std::to_string(twice + index_base_) + " appears twice");
    return;
  }
  if (repeats_removed) {
    ++r.faces_with_repeats_fixed;
    note_at(file_face, where() + ": repeated vertex removed, " + std::to_string(n) + " -> " +
                           std::to_string(idx_.size()) + " vertices");
  }

  // The face joins the mesh in finish(), with all the others at once (connect()).
  out_.file_face.push_back(static_cast<std::uint32_t>(file_face));
  out_.corner_vertex.insert(out_.corner_vertex.end(), idx_.begin(), idx_.end());
  out_.face_start.push_back(static_cast<std::uint32_t>(out_.corner_vertex.size()));
  some_corners_have_normals_ = some_corners_have_normals_ || normals;
  bool normals_usable = normals && all_corners_have_normals_;
  for (const Vec3d& n : nrm_)
    if (normals_usable && !(std::isfinite(n[0]) && std::isfinite(n[1]) && std::isfinite(n[2]))) {
      normals_usable = false;
      normal_not_finite_ = true;
      note_at(file_face, where() + ": a stored normal is not finite; the file's normals are ignored");
    }
  if (normals_usable)
    out_.file_corner_normals.insert(out_.file_corner_normals.end(), nrm_.begin(), nrm_.end());
  else
    all_corners_have_normals_ = false;
}

std::string MeshBuilder::where(std::size_t file_face, std::size_t line) const {
  return (line ? "line " + std::to_string(line) + ": " : std::string()) + "face " +
         std::to_string(file_face);
}

void MeshBuilder::connect() {
  Mesh& m = out_.mesh;
  std::vector<std::uint32_t>& corners = out_.corner_vertex;
  if (build_connectivity(m, out_.face_start, corners)) return;

  // Not clean: one face at a time, in the file's order, copying the vertices a face cannot
  // share, and the record rewritten to name the copies. FaceAdder is add_face without its
  // walks about each corner (face_adder.hpp): k faces at one vertex took O(k) each.
  FaceAdder adder(m);
  const bool lines = out_.face_line.size() == out_.report.faces_in_file;
  LoadReport& r = out_.report;
  std::vector<std::pair<std::size_t, std::string>> split_notes;
  std::size_t split_notes_not_kept = 0;
  for (std::size_t k = 0; k + 1 < out_.face_start.size(); ++k) {
    const std::uint32_t s = out_.face_start[k], e = out_.face_start[k + 1];
    idx_.assign(corners.begin() + s, corners.begin() + e);
    handles_.resize(idx_.size());
    for (std::size_t i = 0; i < idx_.size(); ++i) handles_[i] = Mesh::VertexHandle(int(idx_[i]));
    if (adder.add_face(handles_.data(), handles_.size()).is_valid()) continue;
    // OpenMesh cannot hold this face on the shared vertices. Copy only the vertices that stop
    // it: one whose fan is already closed, and the start of an edge already used on this side
    // (a third face on an edge, or a flipped neighbour). If that is not enough, copy them all.
    // A copy made for an earlier face is reused where it still has room (a second face of a
    // fan that meets the rest of the mesh at one vertex joins the first one's copy).
    std::size_t copies = 0;
    const std::size_t first_new = m.n_vertices();
    auto copy = [&](std::size_t i, bool reuse) {
      const Mesh::VertexHandle original{int(idx_[i])};
      if (handles_[i] != original) return;
      if (reuse) {
        // The first copy that still has room. A copy whose fan has closed never opens again
        // (faces are only added), so the search starts past those met before: a vertex where
        // 10^5 closed fans meet costs one step per face, not one per copy.
        Copies& cs = copies_[idx_[i]];
        while (cs.closed < cs.list.size() && !m.is_boundary(cs.list[cs.closed])) ++cs.closed;
        if (cs.closed < cs.list.size()) {
          handles_[i] = cs.list[cs.closed];
          return;
        }
      }
      const Vec3d p = m.point(original);  // a copy: add_vertex may move the point array
      handles_[i] = m.add_vertex(p);
      out_.file_vertex.push_back(idx_[i]);
      copies_[idx_[i]].list.push_back(handles_[i]);
      ++copies;
    };
    for (std::size_t i = 0; i < idx_.size(); ++i) {
      const Mesh::VertexHandle v = handles_[i];
      if (!m.is_isolated(v) && !m.is_boundary(v)) copy(i, true);
    }
    for (std::size_t i = 0; i < idx_.size(); ++i) {
      const auto h = adder.find_halfedge(handles_[i], handles_[(i + 1) % idx_.size()]);
      if (h.is_valid() && !m.is_boundary(h)) copy(i, true);
    }
    if (!adder.add_face(handles_.data(), handles_.size()).is_valid()) {
      // Copies made just now are still isolated and can take the face; every other corner
      // gets a fresh copy too, so that all of them are isolated and add_face must succeed.
      for (std::size_t i = 0; i < idx_.size(); ++i) {
        if (std::size_t(handles_[i].idx()) >= first_new && m.is_isolated(handles_[i])) continue;
        handles_[i] = Mesh::VertexHandle(int(idx_[i]));
        copy(i, false);
      }
      adder.add_face(handles_.data(), handles_.size());
    }
    for (std::size_t i = 0; i < idx_.size(); ++i)
      corners[s + i] = static_cast<std::uint32_t>(handles_[i].idx());
    ++r.faces_split_off;
    r.vertices_duplicated += copies;
    if (split_notes.size() == LoadReport::kMaxMessages) {
      ++split_notes_not_kept;
      continue;
    }
    std::string which;
    for (std::size_t i = 0; i < idx_.size(); ++i)
      if (std::size_t(handles_[i].idx()) >= out_.file_vertex_count)
        which += (which.empty() ? "" : ", ") + std::to_string(idx_[i] + index_base_);
    const std::size_t file_face = out_.file_face[k];
    split_notes.push_back(
        {file_face, where(file_face, lines ? out_.face_line[file_face] : 0) +
                        " would make a complex (non-manifold or flipped) edge or vertex: kept " +
                        "with its own copy of vertex " + which});
  }
  // Into the file's order: a face's own notes, and the reader's notes made before it, come
  // before its split note.
  std::vector<std::pair<std::size_t, std::string>> merged;
  merged.reserve(notes_.size() + split_notes.size());
  std::size_t i = 0, j = 0;
  while (i < notes_.size() || j < split_notes.size())
    if (j == split_notes.size() || (i < notes_.size() && notes_[i].first <= split_notes[j].first))
      merged.push_back(std::move(notes_[i++]));
    else
      merged.push_back(std::move(split_notes[j++]));
  notes_ = std::move(merged);
  notes_not_kept_ += split_notes_not_kept;
}

void MeshBuilder::finish() {
  if (out_.file_face.empty()) {
    throw InputError(
        path_, "",
        out_.report.faces_in_file == 0
            ? "no faces: the mesh is empty"
            : "no usable face among the file's " + std::to_string(out_.report.faces_in_file));
  }
  connect();
  LoadReport& r = out_.report;
  for (auto& [face, message] : notes_) {
    if (r.messages.size() < LoadReport::kMaxMessages)
      r.messages.push_back(std::move(message));
    else
      ++r.messages_suppressed;
  }
  r.messages_suppressed += notes_not_kept_;
  notes_.clear();
  notes_not_kept_ = 0;
  // The contract (mesh.hpp): a line for every file face and vertex, or none at all.
  if (out_.face_line.size() != out_.report.faces_in_file ||
      out_.vertex_line.size() != out_.file_vertex_count) {
    out_.face_line.clear();
    out_.face_line.shrink_to_fit();
    out_.vertex_line.clear();
    out_.vertex_line.shrink_to_fit();
  }
  if (!all_corners_have_normals_) {
    out_.file_normals_unusable = normal_not_finite_             ? "a stored normal is not finite"
                                 : some_corners_have_normals_ ? "not every face corner has one in it"
                                                              : "";
    out_.file_corner_normals.clear();
    out_.file_corner_normals.shrink_to_fit();
  }
}

}  // namespace detail
}  // namespace meshlit
