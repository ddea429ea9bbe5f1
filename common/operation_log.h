// The operation log: every elementary attempt of every operator, applied or refused, is reported to
// an optional observer (STYLE rules 7 and 11). The viewer replays a run one operation at a time from
// it; tests count with it; nobody pays for it when no observer is set (drivers test the pointer
// before building an event).
//
// An event names vertices by their stable ids (never by handles or indices, which compaction
// invalidates). Arrays in an event (the cavity of an insertion) point into the driver's scratch
// storage and are valid only during the call.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

namespace evomesh {

enum class OperationKind {
  Swap,           // a diagonal swap (2D) or an edge/face swap (3D), paper section 2
  Insertion,      // a point inserted through the constrained Delaunay cavity, section 3
  BoundarySplit,  // a boundary edge split at its midpoint on the true curve, sections 3 and 7
  Collapse,       // an edge collapse, section 2
  MoveSubstep,    // one mesh movement sub-step, sections 6 and 8
  Smooth,         // a vertex relocation (3D sliver removal extension)
};

const char* to_string(OperationKind kind);

/// Why an operation was refused. A legality check (can_X, plan_X, find_X) returns None when nothing
/// refuses the operation; an event's refusal is None when the operation was applied.
enum class Refusal {
  None = 0,        // nothing refuses it: a check passed, an event's operation was applied
  Boundary,        // the edge is a boundary edge (never swapped), or a boundary rule forbids it
  NotConvex,       // the quadrilateral of a swap is not strictly convex
  AlreadyDelaunay, // the swap test (incircle) says the edge is locally Delaunay
  Topology,        // the link condition or manifoldness would break
  Inversion,       // an element would become non-positive
  Quality,         // the result would be worse than the bound
  OutsideDomain,   // a point lies outside the domain (the caller splits a boundary edge instead)
  Encroachment,    // a point lies in the diametral circle of a boundary edge (ditto)
  NoCavity,        // no cavity sees the point from every boundary edge
  TooSmall,        // the operation would create an edge shorter than the termination guard allows
  Stale,           // the queued element no longer exists or changed since it was queued
  Exhausted,       // the driver's limit (halvings, sweeps) is reached
};

const char* to_string(Refusal refusal);

struct OperationEvent {
  OperationKind kind = OperationKind::Swap;
  Refusal refusal = Refusal::None;
  bool applied() const { return refusal == Refusal::None; }

  /// Vertices involved (stable ids): a swap's four quad corners (the old diagonal first), a
  /// collapse's edge (removed vertex first), a boundary split's edge ends and the new vertex, an
  /// insertion's new vertex. -1 where unused.
  std::array<std::int64_t, 4> vertices{{-1, -1, -1, -1}};
  /// A point of interest: the inserted point, the circumcenter that was tried, the collapse target.
  std::array<double, 3> point{{0, 0, 0}};
  /// The circumradius of the triangle (tetrahedron) whose circumcenter is inserted; 0 otherwise.
  double radius = 0.0;
  /// The cavity of an insertion (or the ring of a collapse or 3D swap): `n_cavity` elements of
  /// `cavity_stride` vertex ids each (3 in 2D, 4 in 3D). Valid during the call only.
  const std::int64_t* cavity = nullptr;
  std::size_t n_cavity = 0;
  int cavity_stride = 3;
  /// The stage the attempt belongs to ("swap", "enrich", "coarsen", "move", "boundary", ...).
  const char* stage = "";
  /// How it was done, where an operator has a choice to report (a static string, "" otherwise): a
  /// 3D boundary split's placement ("hermite", "exact surface", "chord: would invert", ...; see
  /// core3d/boundary_enrichment.h).
  const char* detail = "";
};

/// What one `step()` of a resumable driver did: one elementary attempt (Applied or Refused), or
/// nothing because the driver has finished (Done).
enum class StepStatus { Done, Applied, Refused };

class OperationObserver {
public:
  virtual ~OperationObserver() = default;
  virtual void on_operation(const OperationEvent& event) = 0;
};

/// An observer that counts events by kind and outcome (for reports and tests).
class OperationCounter : public OperationObserver {
public:
  void on_operation(const OperationEvent& event) override;
  std::size_t applied(OperationKind kind) const { return applied_[static_cast<std::size_t>(kind)]; }
  std::size_t refused(OperationKind kind) const { return refused_[static_cast<std::size_t>(kind)]; }

private:
  std::array<std::size_t, 6> applied_{};
  std::array<std::size_t, 6> refused_{};
};

}  // namespace evomesh
