// The sweeps of the Jacobi edge scheme (paper section 6, eq 11), shared by the planar and the
// tetrahedral schemes (core2d/jacobi_motion.h, core3d/jacobi_motion.h build the rows and weights;
// this file only iterates).
//
//        phi_0^{n+1} = phi_0^n + eps/S_0 sum_k sigma_0k (phi_k^n - phi_0^n)                      (11)
//
// Sweeping the band that moves instead of the whole mesh
//  A sweep of eq (11) changes phi_0 only where the update d_0 = eps/S_0 sum_k sigma_0k (phi_k - phi_0)
//  is not zero, and d_0 can only change when phi_0 or one of its neighbours changed in the sweep
//  before: a displacement spreads one edge per sweep. The movement stage starts every solve from a
//  displacement that is zero, or close to the answer, away from the moving boundary, so only a band
//  around it changes. The unknowns are put in rings by a breadth-first search from the Dirichlet
//  vertices that move (ring 1 touches one of them), and each sweep evaluates the rings 1..F only:
//
//      sweep 1:  every unknown, in the rows' order (a solve over after it searches nothing);
//                F = 1 + the last ring with an update |d| > drop
//      sweep n:  rings 1..F (all their updates applied, computed from phi^n: plain point Jacobi);
//                F <- F + 1 when some update > drop reached ring F, or when the updates of ring F
//                since it became the front add up to more than drop (the band never shrinks)
//
//  With drop = 0 this is exactly point Jacobi, bit for bit: beyond ring F every update is exactly 0
//  (its stencil has not changed since it was last 0) and the evaluated rings compute the same sums in
//  the same order. A drop > 0 (JacobiMotionOptions::active_drop times the stopping threshold) stops
//  the band at the front of the diffusion, where the displacement is about 1e-8 of the boundary's,
//  instead of one ring further every sweep; beyond it every update stays below 3 drop, so the
//  stopping test on the evaluated rings is sound for all when drop <= threshold / 3.
//
// Cost: one full sweep, then (only when a second sweep is needed) the search and the renumbering, one
//  pass over the edges each, then per sweep one evaluation and one store per unknown of the band; the
//  buffers live in JacobiWorkspace, sized once per stage (no allocation per sweep or per solve).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "common/motion_common.h"

namespace evomesh {

/// The compressed rows of eq (11), without the diagonal: row r (unknown r) lists the vertex index of
/// every neighbour (interior or Dirichlet) and eps sigma_rk / S_r.
struct JacobiRows {
  const int* row_start = nullptr;       // n_unknowns + 1
  const int* neighbour = nullptr;       // vertex index per entry
  const double* weight = nullptr;       // eps sigma_rk / S_r per entry
  const int* unknown2vertex = nullptr;  // n_unknowns
  const int* vertex2unknown = nullptr;  // per vertex index, -1 for Dirichlet ones
  std::size_t n_unknowns = 0;
};

/// The rows over the vectors that hold them (no copy).
inline JacobiRows jacobi_rows(const std::vector<int>& row_start, const std::vector<int>& neighbour, const std::vector<double>& weight,
                              const std::vector<int>& unknown2vertex, const std::vector<int>& vertex2unknown) {
  JacobiRows rows;
  rows.row_start = row_start.data();
  rows.neighbour = neighbour.data();
  rows.weight = weight.data();
  rows.unknown2vertex = unknown2vertex.data();
  rows.vertex2unknown = vertex2unknown.data();
  rows.n_unknowns = unknown2vertex.size();
  return rows;
}

/// The rings, the rows renumbered by ring, and the updates (reused by every solve of a stage).
struct JacobiWorkspace {
  std::vector<int> order;       // position -> unknown: the unknowns by ring (breadth-first order)
  std::vector<int> ring;        // per unknown: its ring
  std::vector<int> ring_end;    // ring_end[q]: the number of unknowns in rings 1..q (ring_end[0] = 0)
  std::vector<int> position;    // per vertex index: its position (unknowns first, then Dirichlet), -1
  std::vector<int> row_start;   // the rows by position, their columns as positions
  std::vector<int> column;
  std::vector<double> weight;
  std::vector<double> values;   // D per position
  std::vector<double> update;   // D per unknown position

  void resize(std::size_t n_unknowns, std::size_t n_entries, std::size_t n_vertices, int dimension) {
    const std::size_t d = static_cast<std::size_t>(dimension);
    order.reserve(n_unknowns);
    ring.assign(n_unknowns, 0);
    ring_end.reserve(n_unknowns + 2);
    position.assign(n_vertices, -1);
    row_start.reserve(n_unknowns + 1);
    column.reserve(n_entries);
    weight.reserve(n_entries);
    values.reserve(d * n_vertices);
    update.assign(d * n_unknowns, 0.0);
  }
};

struct JacobiSweepResult {
  int sweeps = 0;
  double residual = 0.0;        // the largest |d| / eps of the last sweep's evaluated vertices
  bool converged = false;
  std::size_t evaluations = 0;  // vertex updates computed, over all sweeps (a full sweep is n_unknowns)
};

/// Puts the unknowns in rings from the Dirichlet vertices `moving` marks (by vertex index).
inline void jacobi_rings(const JacobiRows& rows, const std::vector<char>& moving, JacobiWorkspace& ws) {
  const std::size_t n = rows.n_unknowns;
  ws.order.clear();
  ws.ring_end.assign(1, 0);
  std::fill(ws.ring.begin(), ws.ring.end(), 0);
  for (std::size_t r = 0; r < n; ++r) {  // ring 1: next to a moving Dirichlet vertex
    for (int e = rows.row_start[r]; e < rows.row_start[r + 1]; ++e) {
      const int k = rows.neighbour[e];
      if (rows.vertex2unknown[k] < 0 && moving[static_cast<std::size_t>(k)]) {
        ws.ring[r] = 1;
        ws.order.push_back(static_cast<int>(r));
        break;
      }
    }
  }
  std::size_t begin = 0;
  int q = 1;
  while (begin < ws.order.size()) {
    const std::size_t end = ws.order.size();
    ws.ring_end.push_back(static_cast<int>(end));
    for (std::size_t i = begin; i < end; ++i) {
      const int r = ws.order[i];
      for (int e = rows.row_start[r]; e < rows.row_start[r + 1]; ++e) {
        const int u = rows.vertex2unknown[rows.neighbour[e]];
        if (u >= 0 && ws.ring[static_cast<std::size_t>(u)] == 0) {
          ws.ring[static_cast<std::size_t>(u)] = q + 1;
          ws.order.push_back(u);
        }
      }
    }
    begin = end;
    ++q;
  }
  // The unknowns no moving vertex reaches: one last ring.
  const int last = static_cast<int>(ws.ring_end.size());
  for (std::size_t r = 0; r < n; ++r)
    if (ws.ring[r] == 0) {
      ws.ring[r] = last;
      ws.order.push_back(static_cast<int>(r));
    }
  if (ws.ring_end.back() != static_cast<int>(ws.order.size())) ws.ring_end.push_back(static_cast<int>(ws.order.size()));
}

/// Renumbers the rows by ring (position i = ws.order[i]; the Dirichlet neighbours after the
/// unknowns) and copies `values` (D per vertex index) to ws.values, so that a band is one
/// contiguous stretch of memory.
template <int D>
void jacobi_renumber(const JacobiRows& rows, const double* values, JacobiWorkspace& ws) {
  const std::size_t n = rows.n_unknowns;
  for (std::size_t i = 0; i < n; ++i) ws.position[static_cast<std::size_t>(rows.unknown2vertex[ws.order[i]])] = static_cast<int>(i);
  ws.values.resize(static_cast<std::size_t>(D) * n);
  for (std::size_t i = 0; i < n; ++i)
    for (int c = 0; c < D; ++c)
      ws.values[D * i + static_cast<std::size_t>(c)] = values[D * static_cast<std::size_t>(rows.unknown2vertex[ws.order[i]]) + static_cast<std::size_t>(c)];
  ws.row_start.assign(1, 0);
  ws.column.clear();
  ws.weight.clear();
  int next = static_cast<int>(n);
  for (std::size_t i = 0; i < n; ++i) {
    const int r = ws.order[i];
    for (int e = rows.row_start[r]; e < rows.row_start[r + 1]; ++e) {
      const int k = rows.neighbour[e];
      int& pos = ws.position[static_cast<std::size_t>(k)];
      if (pos < 0) {  // a Dirichlet vertex met for the first time
        pos = next++;
        for (int c = 0; c < D; ++c) ws.values.push_back(values[D * static_cast<std::size_t>(k) + static_cast<std::size_t>(c)]);
      }
      ws.column.push_back(pos);
      ws.weight.push_back(rows.weight[e]);
    }
    ws.row_start.push_back(static_cast<int>(ws.column.size()));
  }
}

/// Iterates eq (11) on `values` (D interleaved components per vertex index; Dirichlet values are
/// read, never written) until the residual is <= threshold or max_sweeps sweeps are done, on the
/// rings from the Dirichlet vertices `moving` marks (see the header essay; drop = 0: exact point
/// Jacobi).
template <int D>
JacobiSweepResult jacobi_sweeps(const JacobiRows& rows, const std::vector<char>& moving, double* values,
                                double threshold, double drop, double inverse_eps, int max_sweeps,
                                JacobiWorkspace& ws) {
  JacobiSweepResult result;
  if (rows.n_unknowns == 0) {
    result.converged = true;
    return result;
  }
  // Sweep 1 over every unknown in the rows' own order, on the vertex numbering: a solve that is over
  // after one sweep (a cap of 1, or a first guess already converged) pays no search.
  double* update = ws.update.data();
  {
    double largest = 0.0;
    for (std::size_t r = 0; r < rows.n_unknowns; ++r) {
      const double* x0 = values + static_cast<std::ptrdiff_t>(D) * rows.unknown2vertex[r];
      double d[D] = {};
      for (int e = rows.row_start[r]; e < rows.row_start[r + 1]; ++e) {
        const double* xk = values + static_cast<std::ptrdiff_t>(D) * rows.neighbour[e];
        for (int c = 0; c < D; ++c) d[c] += rows.weight[e] * (xk[c] - x0[c]);  // eq (11)
      }
      double size = 0.0;
      for (int c = 0; c < D; ++c) {
        update[D * r + static_cast<std::size_t>(c)] = d[c];
        size = std::max(size, std::abs(d[c]));
      }
      largest = std::max(largest, size);
    }
    for (std::size_t r = 0; r < rows.n_unknowns; ++r) {
      double* x0 = values + static_cast<std::ptrdiff_t>(D) * rows.unknown2vertex[r];
      for (int c = 0; c < D; ++c) x0[c] += update[D * r + static_cast<std::size_t>(c)];
    }
    result.evaluations = rows.n_unknowns;
    result.sweeps = 1;
    result.residual = largest * inverse_eps;  // eq (10) without the relaxation
    if (result.residual <= threshold) {
      result.converged = true;
      return result;
    }
    if (max_sweeps <= 1) return result;
  }
  jacobi_rings(rows, moving, ws);
  // F after sweep 1: one ring beyond the last update > drop.
  int front = 1;
  for (std::size_t r = 0; r < rows.n_unknowns; ++r) {
    double size = 0.0;
    for (int c = 0; c < D; ++c) size = std::max(size, std::abs(update[D * r + static_cast<std::size_t>(c)]));
    if (size > drop) front = std::max(front, ws.ring[r] + 1);
  }
  jacobi_renumber<D>(rows, values, ws);
  const int n_rings = static_cast<int>(ws.ring_end.size()) - 1;
  front = std::min(front, n_rings);
  const int* row_start = ws.row_start.data();
  const int* column = ws.column.data();
  const double* weight = ws.weight.data();
  double* x = ws.values.data();
  auto ring_of = [&](std::size_t i) {  // the ring of position i
    return static_cast<int>(std::upper_bound(ws.ring_end.begin(), ws.ring_end.end(), static_cast<int>(i)) - ws.ring_end.begin());
  };
  double front_sum = 0.0;  // the updates of ring F since it became the front
  for (int sweep = 2; sweep <= max_sweeps; ++sweep) {
    const std::size_t n_band = static_cast<std::size_t>(ws.ring_end[static_cast<std::size_t>(front)]);
    const std::size_t front_begin = static_cast<std::size_t>(ws.ring_end[static_cast<std::size_t>(front - 1)]);
    double largest = 0.0, front_largest = 0.0;
    std::size_t last_large = 0;  // 1 + the position of the last update > drop
    for (std::size_t i = 0; i < n_band; ++i) {
      const double* x0 = x + D * i;
      double d[D] = {};
      for (int e = row_start[i]; e < row_start[i + 1]; ++e) {
        const double* xk = x + static_cast<std::ptrdiff_t>(D) * column[e];
        for (int c = 0; c < D; ++c) d[c] += weight[e] * (xk[c] - x0[c]);  // eq (11)
      }
      double size = 0.0;
      for (int c = 0; c < D; ++c) {
        update[D * i + static_cast<std::size_t>(c)] = d[c];
        size = std::max(size, std::abs(d[c]));
      }
      largest = std::max(largest, size);
      if (size > drop) last_large = i + 1;
      if (i >= front_begin) front_largest = std::max(front_largest, size);
    }
    for (std::size_t i = 0; i < D * n_band; ++i) x[i] += update[i];  // phi^{n+1}
    result.evaluations += n_band;
    result.sweeps = sweep;
    result.residual = largest * inverse_eps;  // eq (10) without the relaxation
    if (result.residual <= threshold) {
      result.converged = true;
      break;
    }
    front_sum += front_largest;
    const int large_ring = last_large == 0 ? 0 : ring_of(last_large - 1);
    if (front < n_rings && (large_ring >= front || front_sum > drop)) {
      ++front;
      front_sum = 0.0;
    }
  }
  // Back to the vertex numbering; the positions are cleared for the next solve.
  for (std::size_t i = 0; i < rows.n_unknowns; ++i)
    for (int c = 0; c < D; ++c)
      values[D * static_cast<std::size_t>(rows.unknown2vertex[ws.order[i]]) + static_cast<std::size_t>(c)] = x[D * i + static_cast<std::size_t>(c)];
  std::fill(ws.position.begin(), ws.position.end(), -1);
  return result;
}

/// One solve of the scheme on its rows (what core2d and core3d JacobiMotion::solve share): marks the
/// moving Dirichlet vertices (a component of `values` not zero), iterates with the options'
/// tolerance (relative to `scale`, the largest boundary component), drop and cap, and fills the
/// report's sweep fields.
template <int D>
void solve_jacobi_rows(const JacobiRows& rows, const std::vector<int>& boundary_vertices, const JacobiMotionOptions& options,
                       double scale, double* values, std::vector<char>& moving, JacobiWorkspace& ws, JacobiMotionReport& report) {
  for (int v : boundary_vertices) {
    char m = 0;
    for (int c = 0; c < D; ++c) m |= values[D * static_cast<std::size_t>(v) + static_cast<std::size_t>(c)] != 0.0 ? 1 : 0;
    moving[static_cast<std::size_t>(v)] = m;
  }
  const double threshold = options.tolerance * scale;
  const JacobiSweepResult sweeps = jacobi_sweeps<D>(rows, moving, values, threshold, options.active_drop * threshold,
                                                    1.0 / options.relaxation, options.max_sweeps, ws);
  report.sweeps = sweeps.sweeps;
  report.residual = sweeps.residual;
  report.converged = sweeps.converged;
  report.evaluations = sweeps.evaluations;
}

}  // namespace evomesh
