#include "meshio/face_adder.hpp"

#include <cassert>
#include <utility>

namespace meshlit::detail {

using HH = Mesh::HalfedgeHandle;
using VH = Mesh::VertexHandle;

FaceAdder::FaceAdder(Mesh& mesh, std::uint32_t walk_limit)
    : m_(mesh), walk_limit_(walk_limit), edges_at_(mesh.n_vertices(), 0) {
  keys_.assign(std::size_t(1) << 10, kEmpty);
  halfedges_.assign(keys_.size(), -1);
  shift_ = 64 - 10;
  for (std::size_t e = 0; e < mesh.n_edges(); ++e) count_edge(HH(int(2 * e)));
  table_crossed();
}

void FaceAdder::table_crossed() {
  for (const VH v : crossed_) {
    const HH start = m_.halfedge_handle(v);
    HH h = start;
    do {
      insert_edge(h);
      h = m_.cw_rotated_halfedge_handle(h);
    } while (h != start);
  }
  crossed_.clear();
}

void FaceAdder::count_edge(HH h) {
  const std::size_t nv = m_.n_vertices();
  if (edges_at_.size() < nv) edges_at_.resize(nv, 0);
  const VH a = m_.from_vertex_handle(h), b = m_.to_vertex_handle(h);
  bool tabled = false;
  for (const VH v : {a, b}) {
    const std::uint32_t k = ++edges_at_[std::size_t(v.idx())];
    if (k == walk_limit_ + 1) crossed_.push_back(v);
    tabled = tabled || k > walk_limit_;
  }
  // An edge made while both ends are under the limit is tabled when one of them crosses it.
  if (tabled) insert_edge(h);
}

void FaceAdder::insert_edge(HH h) {
  int a = m_.from_vertex_handle(h).idx(), b = m_.to_vertex_handle(h).idx(), low_to_high = h.idx();
  if (a > b) {
    std::swap(a, b);
    low_to_high ^= 1;
  }
  const std::uint64_t k = key(a, b);
  std::size_t mask = keys_.size() - 1, i = std::size_t((k * 0x9E3779B97F4A7C15ull) >> shift_);
  for (; keys_[i] != kEmpty; i = (i + 1) & mask)
    if (keys_[i] == k) return;
  if (2 * (used_ + 1) > keys_.size()) {
    grow();
    mask = keys_.size() - 1;
    for (i = std::size_t((k * 0x9E3779B97F4A7C15ull) >> shift_); keys_[i] != kEmpty;
         i = (i + 1) & mask) {
    }
  }
  keys_[i] = k;
  halfedges_[i] = low_to_high;
  ++used_;
}

void FaceAdder::grow() {
  std::vector<std::uint64_t> keys(2 * keys_.size(), kEmpty);
  std::vector<int> halfedges(2 * keys_.size(), -1);
  keys.swap(keys_);
  halfedges.swap(halfedges_);
  --shift_;
  const std::size_t mask = keys_.size() - 1;
  for (std::size_t j = 0; j < keys.size(); ++j) {
    if (keys[j] == kEmpty) continue;
    std::size_t i = std::size_t((keys[j] * 0x9E3779B97F4A7C15ull) >> shift_);
    while (keys_[i] != kEmpty) i = (i + 1) & mask;
    keys_[i] = keys[j];
    halfedges_[i] = halfedges[j];
  }
}

HH FaceAdder::walk(VH from, VH to) const {
  const HH start = m_.halfedge_handle(from);
  if (!start.is_valid()) return HH();
  HH h = start;
  do {
    if (m_.to_vertex_handle(h) == to) return h;
    h = m_.cw_rotated_halfedge_handle(h);
  } while (h != start);
  return HH();
}

HH FaceAdder::find_halfedge(VH from, VH to) const {
  auto edges_at = [this](VH v) {
    return std::size_t(v.idx()) < edges_at_.size() ? edges_at_[std::size_t(v.idx())] : 0u;
  };
  if (edges_at(from) <= walk_limit_) return walk(from, to);
  if (edges_at(to) <= walk_limit_) {
    const HH back = walk(to, from);
    return back.is_valid() ? m_.opposite_halfedge_handle(back) : HH();
  }
  const int a = from.idx(), b = to.idx();
  const std::uint64_t k = a < b ? key(a, b) : key(b, a);
  const std::size_t mask = keys_.size() - 1;
  for (std::size_t i = std::size_t((k * 0x9E3779B97F4A7C15ull) >> shift_); keys_[i] != kEmpty;
       i = (i + 1) & mask)
    if (keys_[i] == k) return HH(a < b ? halfedges_[i] : halfedges_[i] ^ 1);
  return HH();
}

// OpenMesh's PolyConnectivity::add_face, in its order: checks that change nothing, then the
// new edges, the face, the links (collected, then set), and last the vertices whose halfedge
// was inside the new face.
Mesh::FaceHandle FaceAdder::add_face(const VH* v, std::size_t n) {
  assert(n > 2);
  if (side_.size() < n) side_.resize(n);
  links_.clear();
  auto after = [n](std::size_t i) { return i + 1 < n ? i + 1 : 0; };

  // Every corner must have a gap (be a boundary vertex or unused), every edge already there a
  // free side.
  for (std::size_t i = 0; i < n; ++i) {
    if (!m_.is_boundary(v[i])) return Mesh::FaceHandle();
    Side& s = side_[i];
    s.halfedge = find_halfedge(v[i], v[after(i)]);
    s.is_new = !s.halfedge.is_valid();
    s.needs_adjust = false;
    if (!s.is_new && !m_.is_boundary(s.halfedge)) return Mesh::FaceHandle();
  }

  // Two edges already there meeting at a corner, not linked one to the other along the
  // boundary: what lies between them moves to another gap at that corner, found by turning
  // about it from the second edge; none but the face's own is no room.
  for (std::size_t i = 0; i < n; ++i) {
    const Side &a = side_[i], &b = side_[after(i)];
    if (a.is_new || b.is_new) continue;
    const HH inner_prev = a.halfedge, inner_next = b.halfedge;
    if (m_.next_halfedge_handle(inner_prev) == inner_next) continue;
    HH gap_prev = m_.opposite_halfedge_handle(inner_next);
    do
      gap_prev = m_.opposite_halfedge_handle(m_.next_halfedge_handle(gap_prev));
    while (!m_.is_boundary(gap_prev));
    if (gap_prev == inner_prev) return Mesh::FaceHandle();
    const HH gap_next = m_.next_halfedge_handle(gap_prev);
    links_.emplace_back(gap_prev, m_.next_halfedge_handle(inner_prev));
    links_.emplace_back(m_.prev_halfedge_handle(inner_next), gap_next);
    links_.emplace_back(inner_prev, inner_next);
  }

  for (std::size_t i = 0; i < n; ++i) {
    Side& s = side_[i];
    if (!s.is_new) continue;
    s.halfedge = m_.new_edge(v[i], v[after(i)]);
    count_edge(s.halfedge);
  }

  const Mesh::FaceHandle f = m_.new_face();
  m_.set_halfedge_handle(f, side_[n - 1].halfedge);

  // At each corner, between the edge coming in (inner_prev) and the one going out (inner_next).
  // A vertex's halfedge set here is read again at a later corner only if the face names the
  // vertex twice, which it does not; links wait until all corners are seen.
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t j = after(i);
    const VH corner = v[j];
    const HH inner_prev = side_[i].halfedge, inner_next = side_[j].halfedge;
    const bool prev_new = side_[i].is_new, next_new = side_[j].is_new;
    if (prev_new || next_new) {
      const HH outer_prev = m_.opposite_halfedge_handle(inner_next);
      const HH outer_next = m_.opposite_halfedge_handle(inner_prev);
      if (prev_new && !next_new) {
        links_.emplace_back(m_.prev_halfedge_handle(inner_next), outer_next);
        m_.set_halfedge_handle(corner, outer_next);
      } else if (!prev_new) {
        const HH boundary_next = m_.next_halfedge_handle(inner_prev);
        links_.emplace_back(outer_prev, boundary_next);
        m_.set_halfedge_handle(corner, boundary_next);
      } else if (!m_.halfedge_handle(corner).is_valid()) {
        m_.set_halfedge_handle(corner, outer_next);
        links_.emplace_back(outer_prev, outer_next);
      } else {
        const HH boundary_next = m_.halfedge_handle(corner);
        links_.emplace_back(m_.prev_halfedge_handle(boundary_next), outer_next);
        links_.emplace_back(outer_prev, boundary_next);
      }
      links_.emplace_back(inner_prev, inner_next);
    } else {
      side_[j].needs_adjust = m_.halfedge_handle(corner) == inner_next;
    }
    m_.set_face_handle(inner_prev, f);
  }
  for (const auto& [from, to] : links_) m_.set_next_halfedge_handle(from, to);

  // A corner whose halfedge now has this face: the first boundary halfedge turning clockwise
  // about it from there (OpenMesh's adjust_outgoing_halfedge), if it has one.
  for (std::size_t i = 0; i < n; ++i) {
    if (!side_[i].needs_adjust) continue;
    const HH start = m_.halfedge_handle(v[i]);
    HH h = start;
    do {
      if (m_.is_boundary(h)) {
        m_.set_halfedge_handle(v[i], h);
        break;
      }
      h = m_.cw_rotated_halfedge_handle(h);
    } while (h != start);
  }
  // The vertices that went past the limit, now that their edges are linked about them.
  table_crossed();
  return f;
}

}  // namespace meshlit::detail
