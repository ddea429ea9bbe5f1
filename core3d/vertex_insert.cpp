#include "core3d/vertex_insert.h"
#include "core3d/check.h"

#include "common/element_transfer.h"
#include "common/error.h"
#include "common/predicates.h"

#include <algorithm>
#include <cmath>

namespace evomesh::core3d {

namespace {

// The corners of t with corner i replaced by p: the tetrahedron p makes with face i, oriented as t.
std::array<Point3, 4> with_corner(const TetMesh& mesh, int t, int i, const Point3& p) {
  std::array<Point3, 4> x = mesh.tet_points(t);
  x[static_cast<std::size_t>(i)] = p;
  return x;
}

Orientation orient(const std::array<Point3, 4>& x) { return orient3d(x[0], x[1], x[2], x[3]); }

std::uint32_t next_random(std::uint32_t& state) {
  state ^= state << 13;
  state ^= state >> 17;
  state ^= state << 5;
  return state;
}

std::uint64_t edge_key(int a, int b) {
  if (a > b) std::swap(a, b);
  return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(a)) << 32) | static_cast<std::uint32_t>(b);
}

std::size_t edge_hash(std::uint64_t key) {
  key *= 0x9E3779B97F4A7C15ull;
  return static_cast<std::size_t>(key ^ (key >> 31));
}

// Classifies p against t: -1 when some face separates p strictly, else the number of zero
// orientations (0 inside, 1 on a face, 2 on an edge, 3 at a vertex).
int classify(const TetMesh& mesh, int t, const Point3& p) {
  int zeros = 0;
  for (int i = 0; i < 4; ++i) {
    const Orientation o = orient(with_corner(mesh, t, i, p));
    if (o == Orientation::Negative) return -1;
    if (o == Orientation::Zero) ++zeros;
  }
  return zeros;
}

Location location_of(int zeros) {
  switch (zeros) {
    case 0: return Location::Inside;
    case 1: return Location::OnFace;
    case 2: return Location::OnEdge;
    default: return Location::OnVertex;
  }
}

}  // namespace

PointLocation locate_point(const TetMesh& mesh, const Point3& p, int start_tet) {
  EVOMESH_ASSERT(start_tet >= 0 && static_cast<std::size_t>(start_tet) < mesh.n_tet_slots() && !mesh.is_deleted(start_tet));
  PointLocation result;
  std::uint32_t state = static_cast<std::uint32_t>(start_tet) * 2654435761u + 0x6D2B79F5u;
  if (state == 0) state = 1;
  const int max_steps = 4 * static_cast<int>(mesh.n_tet_slots()) + 100;
  int t = start_tet;
  while (result.steps < max_steps) {
    ++result.steps;
    const int first = static_cast<int>(next_random(state) & 3u);
    int zeros = 0;
    int next = -1;
    for (int k = 0; k < 4; ++k) {
      const int i = (first + k) & 3;
      const Orientation o = orient(with_corner(mesh, t, i, p));
      if (o == Orientation::Zero) ++zeros;
      if (o != Orientation::Negative) continue;
      const int n = mesh.neighbours(t)[static_cast<std::size_t>(i)];
      if (!is_tet(n)) {
        result.where = Location::Outside;
        result.tet = t;
        result.boundary_face = boundary_face_of(n);
        return result;
      }
      next = n;
      break;
    }
    if (next < 0) {
      result.where = location_of(zeros);
      result.tet = t;
      return result;
    }
    t = next;
  }
  for (int s = 0; s < static_cast<int>(mesh.n_tet_slots()); ++s) {
    if (mesh.is_deleted(s)) continue;
    const int zeros = classify(mesh, s, p);
    if (zeros >= 0) {
      result.where = location_of(zeros);
      result.tet = s;
      return result;
    }
  }
  result.where = Location::Outside;
  result.tet = -1;
  return result;
}

CavityInserter::CavityInserter(TetMesh& mesh) : mesh_(mesh) {}

void CavityInserter::set_mark(int t, bool on) {
  const std::size_t k = static_cast<std::size_t>(t);
  if (k >= mark_.size()) mark_.resize(std::max(k + 1, mesh_.n_tet_slots()), 0);
  mark_[k] = on ? 1 : 0;
}

void CavityInserter::clear_marks() {
  for (int t : cavity_) set_mark(t, false);
}

void CavityInserter::collect_boundary() {
  boundary_.clear();
  for (int t : cavity_) {
    const auto& nb = mesh_.neighbours(t);
    for (int i = 0; i < 4; ++i) {
      const int n = nb[static_cast<std::size_t>(i)];
      if (is_tet(n) && in_cavity(n)) continue;
      int back = -1;
      if (is_tet(n))
        for (int j = 0; j < 4; ++j)
          if (mesh_.neighbours(n)[static_cast<std::size_t>(j)] == t) back = j;
      boundary_.push_back(CavityFace{t, i, n, back});
    }
  }
}

// Fills remove_ with the tetrahedra to take out of the cavity (see the header, step 2).
bool CavityInserter::find_violations() {
  remove_.clear();
  collect_boundary();
  if (vertex_mark_.size() < mesh_.n_vertices()) vertex_mark_.resize(mesh_.n_vertices(), 0);
  std::size_t size = 16;
  while (size < 4 * boundary_.size()) size *= 2;
  edges_.assign(size, EdgeSlot{0, 0, -1});
  const std::size_t mask = size - 1;
  for (const CavityFace& f : boundary_) {
    {  // the new tetrahedron on this face must be positive and usable (core3d/check.h), else shrink
      const std::array<Point3, 4> x = with_corner(mesh_, f.tet, f.local, point_);
      if (orient(x) != Orientation::Positive || !usable_tetrahedron(x[0], x[1], x[2], x[3])) remove_.push_back(f.tet);
    }
    const auto& v = mesh_.tet(f.tet);
    for (int k = 0; k < 3; ++k) {
      const int a = v[static_cast<std::size_t>(kFaceVertices[f.local][k])];
      const int b = v[static_cast<std::size_t>(kFaceVertices[f.local][(k + 1) % 3])];
      vertex_mark_[static_cast<std::size_t>(a)] = 1;
      const std::uint64_t key = edge_key(a, b) + 1;
      std::size_t h = edge_hash(key) & mask;
      while (edges_[h].key != 0 && edges_[h].key != key) h = (h + 1) & mask;
      if (edges_[h].key == 0) edges_[h] = EdgeSlot{key, 0, -1};
      if (++edges_[h].tet > 2) remove_.push_back(f.tet);
    }
  }
  for (int t : cavity_)
    for (int v : mesh_.tet(t)) {
      int& mark = vertex_mark_[static_cast<std::size_t>(v)];
      if (mark == 0 && t != seed_) {
        remove_.push_back(t);
        mark = 2;  // one tetrahedron removed per lost vertex and pass
      }
    }
  for (int t : cavity_)
    for (int v : mesh_.tet(t)) vertex_mark_[static_cast<std::size_t>(v)] = 0;
  return !remove_.empty();
}

void CavityInserter::reconnect_from_seed() {
  scratch_.clear();
  if (!in_cavity(seed_)) return;
  scratch_.push_back(seed_);
  mark_[static_cast<std::size_t>(seed_)] = 2;
  for (std::size_t k = 0; k < scratch_.size(); ++k)
    for (int n : mesh_.neighbours(scratch_[k]))
      if (is_tet(n) && in_cavity(n) && mark_[static_cast<std::size_t>(n)] == 1) {
        mark_[static_cast<std::size_t>(n)] = 2;
        scratch_.push_back(n);
      }
  for (int t : cavity_)
    if (mark_[static_cast<std::size_t>(t)] == 1) mark_[static_cast<std::size_t>(t)] = 0;
  cavity_.swap(scratch_);
  for (int t : cavity_) mark_[static_cast<std::size_t>(t)] = 1;
}

Refusal CavityInserter::find_cavity(const Point3& p, int seed_tet) {
  EVOMESH_ASSERT(seed_tet >= 0 && static_cast<std::size_t>(seed_tet) < mesh_.n_tet_slots() && !mesh_.is_deleted(seed_tet));
  clear_marks();
  cavity_.clear();
  boundary_.clear();
  found_ = false;
  shrunk_ = false;
  point_ = p;
  seed_ = seed_tet;
  const int zeros = classify(mesh_, seed_tet, p);
  if (zeros < 0 || zeros == 3) return Refusal::NoCavity;

  set_mark(seed_tet, true);
  cavity_.push_back(seed_tet);
  for (std::size_t k = 0; k < cavity_.size(); ++k) {
    const int t = cavity_[k];
    for (int n : mesh_.neighbours(t)) {
      if (!is_tet(n) || in_cavity(n)) continue;
      const auto x = mesh_.tet_points(n);
      if (insphere(x[0], x[1], x[2], x[3], p) != Orientation::Positive) continue;
      set_mark(n, true);
      cavity_.push_back(n);
    }
  }

  while (find_violations()) {
    if (std::find(remove_.begin(), remove_.end(), seed_) != remove_.end()) {
      clear_marks();
      cavity_.clear();
      boundary_.clear();
      return Refusal::NoCavity;
    }
    shrunk_ = true;
    for (int t : remove_) set_mark(t, false);
    reconnect_from_seed();
  }
  found_ = true;
  return Refusal::None;
}

const std::vector<std::int64_t>& CavityInserter::cavity_ids() {
  cavity_ids_.clear();
  for (int t : cavity_)
    for (int v : mesh_.tet(t)) cavity_ids_.push_back(mesh_.id(v));
  return cavity_ids_;
}

int CavityInserter::insert(const Point3& p) {
  EVOMESH_ASSERT_MSG(found_ && p == point_, "insert without a successful find_cavity for this point");
  found_ = false;

  // Barycentric coordinates of p in the seed (a construction: plain doubles, clamped).
  const std::array<int, 4> corners = mesh_.tet(seed_);
  const int region = mesh_.region(seed_);
  std::array<double, 4> weight{};
  double total = 0;
  for (int i = 0; i < 4; ++i) {
    const auto x = with_corner(mesh_, seed_, i, p);
    weight[static_cast<std::size_t>(i)] = std::max(0.0, orient3d_value(x[0], x[1], x[2], x[3]));
    total += weight[static_cast<std::size_t>(i)];
  }
  for (double& w : weight) w = total > 0 ? w / total : 0.25;
  int nearest = 0;
  for (int i = 1; i < 4; ++i)
    if (weight[static_cast<std::size_t>(i)] > weight[static_cast<std::size_t>(nearest)]) nearest = i;

  const int v = mesh_.add_vertex(p);
  double rho = 0;
  for (int i = 0; i < 4; ++i) rho += weight[static_cast<std::size_t>(i)] * mesh_.rho(corners[static_cast<std::size_t>(i)]);
  mesh_.set_rho(v, rho);
  for (int f = 0; f < mesh_.n_fields(); ++f) {
    const TransferRule rule = mesh_.field_info(f).rule;
    for (int c = 0; c < 3; ++c) {
      double value = 0;
      if (rule == TransferRule::Interpolate || rule == TransferRule::MoveWithVertex) {
        for (int i = 0; i < 4; ++i) value += weight[static_cast<std::size_t>(i)] * mesh_.field(corners[static_cast<std::size_t>(i)], f, c);
      } else if (rule == TransferRule::KeepSurvivor) {
        value = mesh_.field(corners[static_cast<std::size_t>(nearest)], f, c);
      }
      mesh_.field(v, f, c) = value;
    }
  }

  fan_.clear();
  for (const CavityFace& f : boundary_) {
    std::array<int, 4> tv = mesh_.tet(f.tet);
    tv[static_cast<std::size_t>(f.local)] = v;
    fan_.push_back(tv);
  }
  clear_marks();
  ElementPatch<TetMesh> patch(mesh_);  // the element fields: the cavity's tetrahedra become the ball's
  for (int t : cavity_) patch.add_old(t);
  for (int t : cavity_) mesh_.delete_tet(t);

  std::size_t size = 16;
  while (size < 4 * boundary_.size()) size *= 2;
  edges_.assign(size, EdgeSlot{0, -1, -1});
  const std::size_t mask = size - 1;
  new_tets_.clear();
  for (std::size_t k = 0; k < boundary_.size(); ++k) {
    const CavityFace& f = boundary_[k];
    const std::array<int, 4>& tv = fan_[k];
    const int nt = mesh_.add_tet(tv, region);
    new_tets_.push_back(nt);
    mesh_.attach(nt, f.local, f.outside, f.back);
    // Face j (j != local) holds p and the boundary edge of the two corners other than j and local.
    for (int j = 0; j < 4; ++j) {
      if (j == f.local) continue;
      int a = -1, b = -1;
      for (int m = 0; m < 4; ++m) {
        if (m == j || m == f.local) continue;
        (a < 0 ? a : b) = tv[static_cast<std::size_t>(m)];
      }
      const std::uint64_t key = edge_key(a, b) + 1;
      std::size_t h = edge_hash(key) & mask;
      while (edges_[h].key != 0 && edges_[h].key != key) h = (h + 1) & mask;
      if (edges_[h].key == key) mesh_.link_faces(nt, j, edges_[h].tet, edges_[h].local);
      else edges_[h] = EdgeSlot{key, nt, j};
    }
  }
  patch.finish(new_tets_.data(), static_cast<int>(new_tets_.size()));
  cavity_.clear();
  boundary_.clear();
  return v;
}

}  // namespace evomesh::core3d
