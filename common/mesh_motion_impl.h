// The definitions of MeshMover<Mesh> (common/mesh_motion.h). Included only by the one translation
// unit of each dimension that instantiates it (core2d/mesh_motion.cpp, core3d/mesh_motion.cpp), so
// that the driver is compiled twice in all, not once per user.
#pragma once

#include "common/deformation.h"
#include "common/error.h"
#include "common/mesh_motion.h"
#include "common/motion_exchange.h"
#include "common/moved_fields.h"

#include <algorithm>
#include <limits>
#include <utility>

namespace evomesh {

/// The motion with the part's cut named (common/motion_exchange.h), for the boundary rule.
inline BoundaryMotion with_cut(const BoundaryMotion& motion, const MotionExchange* exchange) {
  BoundaryMotion out = motion;
  if (exchange) out.cut_tag = exchange->interface_tag();
  return out;
}

template <class Mesh>
MeshMover<Mesh>::MeshMover(Mesh& mesh, const BoundaryMotion& motion, const MeshMotionOptions& options, OperationObserver* observer)
    : mesh_(mesh), motion_(motion), resolved_(mesh, with_cut(motion, options.exchange)), options_(options), observer_(observer),
      control_(options) {
  start_ = positions(mesh);
  MotionExchange* exchange = options.exchange;
  switch (options.scheme) {
    case MotionScheme::Jacobi: jacobi_ = std::make_unique<JacobiMotion<dim>>(build_motion_topology(mesh, exchange), start_, options.jacobi, exchange); break;
    case MotionScheme::Laplace: laplace_ = std::make_unique<LaplaceMotion<dim>>(build_motion_topology(mesh, exchange), start_, options.laplace, exchange); break;
    case MotionScheme::Elastic: elastic_ = std::make_unique<ElasticMotion<dim>>(build_motion_topology(mesh, exchange), start_, options.elastic, exchange); break;
  }
  const MotionTopology<dim>& t = topology();
  current_ = start_;
  candidate_ = start_;
  start_shapes_ = Traits::shapes(mesh);
  reference_inverse_.resize(t.n_elements());
  const Point3* p[dim + 1];
  for (std::size_t k = 0; k < t.n_elements(); ++k) {
    t.corners(start_, k, p);
    reference_inverse_[k] = Simplex<dim>::inverse_edge_matrix(p);  // T^{-1} for eq (17)
  }
  sigma_min_.assign(mesh.n_element_slots(), 1.0);
  sigma_max_.assign(mesh.n_element_slots(), 1.0);
  attempt_sigma_min_.assign(t.n_elements(), 1.0);
  attempt_sigma_max_.assign(t.n_elements(), 1.0);
  boundary_.assign(mesh.n_vertex_slots(), Point3{0, 0, 0});
  displacement_.assign(mesh.n_vertex_slots(), Point3{0, 0, 0});
  previous_.assign(mesh.n_vertex_slots(), Point3{0, 0, 0});
}

template <class Mesh>
MeshMover<Mesh>::~MeshMover() = default;

template <class Mesh>
const MotionTopology<MeshMover<Mesh>::dim>& MeshMover<Mesh>::topology() const {
  if (jacobi_) return jacobi_->topology();
  if (laplace_) return laplace_->topology();
  return elastic_->topology();
}

template <class Mesh>
void MeshMover<Mesh>::solve_interior() {
  if (jacobi_)
    last_jacobi_ = jacobi_->solve(displacement_);
  else if (laplace_)
    last_linear_ = laplace_->solve(displacement_);
  else
    last_linear_ = elastic_->solve(displacement_);
}

template <class Mesh>
void MeshMover<Mesh>::update_scheme() {
  if (jacobi_)
    jacobi_->update_geometry(current_);
  else if (laplace_)
    laplace_->update_geometry(current_);
  else
    elastic_->update_geometry(current_);
}

template <class Mesh>
typename MeshMover<Mesh>::Check MeshMover<Mesh>::check_attempt() {
  const MotionTopology<dim>& t = topology();
  Check check;
  check.min_sigma = std::numeric_limits<double>::infinity();
  const Point3* p[dim + 1];
  for (std::size_t k = 0; k < t.n_elements(); ++k) {
    t.corners(candidate_, k, p);
    if (!Simplex<dim>::is_positive(p)) {
      // Decided exactly (STYLE rule 10); the attempt is refused, nothing else is needed.
      check.inverted = true;
      check.min_sigma = 0.0;
      check.worst_element = static_cast<int>(k);
      return check;
    }
    // eq (17): A = T~ T^{-1}, T~ the moved edge matrix.
    const SingularValues sv = singular_values(deformation_matrix<dim>(p, reference_inverse_[k]));
    attempt_sigma_min_[k] = sv.sigma_min;
    attempt_sigma_max_[k] = sv.sigma_max;
    if (sv.sigma_min < check.min_sigma) {
      check.min_sigma = sv.sigma_min;
      check.worst_element = static_cast<int>(k);
    }
  }
  if (t.n_elements() == 0) check.min_sigma = 1.0;
  return check;
}

template <class Mesh>
typename MeshMover<Mesh>::Check MeshMover<Mesh>::check_everywhere() {
  Check check = check_attempt();
  MotionExchange* exchange = options_.exchange;
  if (exchange == nullptr) return check;
  // Every part takes the same verdict (the offending element is named where it is).
  const bool inverted = exchange->max(check.inverted ? 1.0 : 0.0) > 0.0;
  const double min_sigma = inverted ? 0.0 : exchange->min(check.min_sigma);
  if (inverted != check.inverted || min_sigma != check.min_sigma) check.worst_element = -1;
  check.inverted = inverted;
  check.min_sigma = min_sigma;
  return check;
}

template <class Mesh>
void MeshMover<Mesh>::emit(Refusal refusal, double fraction, double s_try, const Check& check) {
  if (observer_ == nullptr) return;
  OperationEvent event;
  event.kind = OperationKind::MoveSubstep;
  event.refusal = refusal;
  event.stage = "move";
  event.point = {{fraction, s_try, check.min_sigma}};
  if (refusal != Refusal::None && check.worst_element >= 0) {
    const std::size_t k = static_cast<std::size_t>(check.worst_element);
    for (std::size_t i = 0; i < dim + 1; ++i) event.vertices[i] = mesh_.id(topology().element2vertex[(dim + 1) * k + i]);
  }
  observer_->on_operation(event);
}

template <class Mesh>
StepStatus MeshMover<Mesh>::step() {
  if (done_) return StepStatus::Done;
  const MotionTopology<dim>& t = topology();
  const double fraction = control_.fraction();
  const double s_try = fraction == 1.0 ? 1.0 : reached_ + fraction * (1.0 - reached_);
  const double step = s_try - reached_;
  if (!(step > 0.0)) {  // no representable progress left: as good as exhausted
    done_ = failed_ = true;
    carry_fields_through_move(mesh_, start_, options_.exchange);
    return StepStatus::Done;
  }
  ++n_attempts_;

  // The boundary at s' (exactly on the prescribed path), the interior by the scheme.
  resolved_.displacement(mesh_, s_try, start_, boundary_);
  if (options_.exchange) {
    // A shared boundary vertex moves as the parts that move it say: one that holds no boundary facet
    // there (borrowed), or whose rule leaves it fixed (its moving facet may be across the cut), has
    // no say; when none has, it stays.
    constexpr double kNoSay = -std::numeric_limits<double>::infinity();
    for (int v : t.boundary_vertices) {
      Point3& d = boundary_[static_cast<std::size_t>(v)];
      if (d[0] == 0.0 && d[1] == 0.0 && d[2] == 0.0) d = {kNoSay, kNoSay, kNoSay};
    }
    for (int v : t.borrowed_vertices) boundary_[static_cast<std::size_t>(v)] = {kNoSay, kNoSay, kNoSay};
    options_.exchange->max_shared(boundary_[0].data(), boundary_.size(), 3);
    for (int v : t.boundary_vertices) {
      Point3& d = boundary_[static_cast<std::size_t>(v)];
      if (d[0] == kNoSay) d = {0, 0, 0};
    }
  }
  const double guess_scale = previous_step_ > 0.0 ? step / previous_step_ : 0.0;
  for (int v : t.boundary_vertices) {
    const std::size_t i = static_cast<std::size_t>(v);
    for (std::size_t c = 0; c < 3; ++c) displacement_[i][c] = start_[i][c] + boundary_[i][c] - current_[i][c];
  }
  for (int v : t.unknown2vertex) {
    const std::size_t i = static_cast<std::size_t>(v);
    for (std::size_t c = 0; c < 3; ++c) displacement_[i][c] = previous_[i][c] * guess_scale;
  }
  solve_interior();
  // The candidate points; the mesh itself changes only if they pass (STYLE rule 2: no do and undo).
  for (int v : t.boundary_vertices) {
    const std::size_t i = static_cast<std::size_t>(v);
    for (std::size_t c = 0; c < 3; ++c) candidate_[i][c] = start_[i][c] + boundary_[i][c];
  }
  for (int v : t.unknown2vertex) {
    const std::size_t i = static_cast<std::size_t>(v);
    for (std::size_t c = 0; c < 3; ++c) candidate_[i][c] = current_[i][c] + displacement_[i][c];
  }
  std::swap(previous_, displacement_);
  previous_step_ = step;

  const Check check = check_everywhere();
  if (check.inverted || check.min_sigma < options_.sigma_min_limit) {
    last_refusal_ = check.inverted ? Refusal::Inversion : Refusal::Quality;
    if (!control_.refused(check.inverted, min_sigma_, check.min_sigma)) {
      done_ = failed_ = true;
      carry_fields_through_move(mesh_, start_, options_.exchange);
      emit(Refusal::Exhausted, fraction, s_try, check);
    } else {
      emit(last_refusal_, fraction, s_try, check);
    }
    return StepStatus::Refused;
  }

  reached_ = s_try;
  ++n_substeps_;
  for (int v : t.boundary_vertices) mesh_.set_position(v, candidate_[static_cast<std::size_t>(v)]);
  for (int v : t.unknown2vertex) mesh_.set_position(v, candidate_[static_cast<std::size_t>(v)]);
  // Both hold every unmoved vertex at its start position, so swapping keeps them complete.
  std::swap(current_, candidate_);
  for (std::size_t k = 0; k < t.n_elements(); ++k) {
    const std::size_t slot = static_cast<std::size_t>(t.elements[k]);
    sigma_min_[slot] = attempt_sigma_min_[k];
    sigma_max_[slot] = attempt_sigma_max_[k];
  }
  min_sigma_ = check.min_sigma;
  if (options_.move_curves) Traits::move_shapes(mesh_, start_shapes_, motion_, reached_);
  emit(Refusal::None, fraction, s_try, check);
  control_.accepted();
  if (reached_ == 1.0) {
    done_ = true;
  } else if (control_.over_budget(min_sigma_)) {
    done_ = failed_ = budget_spent_ = true;  // the deformation budget is spent: stop here
  }
  if (done_) {
    carry_fields_through_move(mesh_, start_, options_.exchange);  // the fields of space, at the stage's end (common/moved_fields.h)
  } else {
    update_scheme();
  }
  return StepStatus::Applied;
}

template <class Mesh>
bool MeshMover<Mesh>::run() {
  while (step() != StepStatus::Done) {
  }
  return !failed_;
}

}  // namespace evomesh
