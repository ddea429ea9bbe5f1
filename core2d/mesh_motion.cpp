#include "core2d/mesh_motion.h"

#include "common/deformation.h"
#include "common/error.h"
#include "common/predicates.h"

#include <Eigen/Core>

#include <algorithm>
#include <limits>
#include <utility>

namespace evomesh::core2d {

MeshMover::MeshMover(TriMesh& mesh, const BoundaryMotion& motion, const MeshMotionOptions& options,
                     OperationObserver* observer)
    : mesh_(mesh), motion_(motion), resolved_(mesh, motion), options_(options), observer_(observer), control_(options) {
  switch (options.scheme) {
    case MotionScheme::Jacobi:
      jacobi_ = std::make_unique<JacobiMotion>(mesh, options.jacobi);
      topology_ = &jacobi_->topology();
      break;
    case MotionScheme::Laplace:
      laplace_ = std::make_unique<LaplaceMotion>(mesh, options.laplace);
      topology_ = &laplace_->topology();
      break;
    case MotionScheme::Elastic:
      elastic_ = std::make_unique<ElasticMotion>(mesh, options.elastic);
      topology_ = &elastic_->topology();
      break;
  }
  const MotionTopology& t = *topology_;
  start_ = vertex_positions(mesh);
  current_ = start_;
  candidate_ = start_;
  start_curves_ = mesh.curves();
  reference_inverse_.resize(t.n_faces());
  for (std::size_t k = 0; k < t.n_faces(); ++k) {
    const Vec3& a = start_[static_cast<std::size_t>(t.face2vertex[3 * k])];
    const Vec3& b = start_[static_cast<std::size_t>(t.face2vertex[3 * k + 1])];
    const Vec3& c = start_[static_cast<std::size_t>(t.face2vertex[3 * k + 2])];
    // T_0 = (x1 - x0, x2 - x0) of eq (14), columns; its inverse for eq (17).
    const double t00 = b[0] - a[0], t01 = c[0] - a[0], t10 = b[1] - a[1], t11 = c[1] - a[1];
    const double det = t00 * t11 - t01 * t10;
    EVOMESH_ASSERT_MSG(det > 0.0, "the mesh must be valid at the start of a movement stage");
    reference_inverse_[k] = {t11 / det, -t01 / det, -t10 / det, t00 / det};
  }
  sigma_min_.assign(mesh.n_faces(), 1.0);
  sigma_max_.assign(mesh.n_faces(), 1.0);
  attempt_sigma_min_.assign(t.n_faces(), 1.0);
  attempt_sigma_max_.assign(t.n_faces(), 1.0);
  boundary_.assign(mesh.n_vertices(), Vec3(0, 0, 0));
  displacement_.assign(mesh.n_vertices(), Vec3(0, 0, 0));
  previous_.assign(mesh.n_vertices(), Vec3(0, 0, 0));
}

MeshMover::~MeshMover() = default;

void MeshMover::solve_interior() {
  if (jacobi_)
    last_jacobi_ = jacobi_->solve(displacement_);
  else if (laplace_)
    last_linear_ = laplace_->solve(displacement_);
  else
    last_linear_ = elastic_->solve(displacement_);
}

MeshMover::Check MeshMover::check_attempt() {
  const MotionTopology& t = *topology_;
  const Vec3* points = candidate_.data();
  Check check;
  check.min_sigma = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < t.n_faces(); ++k) {
    const Vec3& a = points[t.face2vertex[3 * k]];
    const Vec3& b = points[t.face2vertex[3 * k + 1]];
    const Vec3& c = points[t.face2vertex[3 * k + 2]];
    if (orient2d(a.data(), b.data(), c.data()) != Orientation::Positive) {
      // Decided exactly (STYLE rule 10); the attempt is refused, nothing else is needed.
      check.inverted = true;
      check.min_sigma = 0.0;
      check.worst_face = static_cast<int>(k);
      return check;
    }
    // eq (17): A = T~ T^{-1}, T~ the moved edge matrix.
    const std::array<double, 4>& inverse = reference_inverse_[k];
    const double m00 = b[0] - a[0], m01 = c[0] - a[0], m10 = b[1] - a[1], m11 = c[1] - a[1];
    Eigen::Matrix2d A;
    A << m00 * inverse[0] + m01 * inverse[2], m00 * inverse[1] + m01 * inverse[3], m10 * inverse[0] + m11 * inverse[2],
        m10 * inverse[1] + m11 * inverse[3];
    const SingularValues sv = singular_values(A);
    attempt_sigma_min_[k] = sv.sigma_min;
    attempt_sigma_max_[k] = sv.sigma_max;
    if (sv.sigma_min < check.min_sigma) {
      check.min_sigma = sv.sigma_min;
      check.worst_face = static_cast<int>(k);
    }
  }
  if (t.n_faces() == 0) check.min_sigma = 1.0;
  return check;
}

void MeshMover::emit(Refusal refusal, double fraction, double s_try, const Check& check) {
  if (observer_ == nullptr) return;
  OperationEvent event;
  event.kind = OperationKind::MoveSubstep;
  event.refusal = refusal;
  event.stage = "move";
  event.point = {{fraction, s_try, check.min_sigma}};
  if (refusal != Refusal::Applied && check.worst_face >= 0) {
    const std::size_t k = static_cast<std::size_t>(check.worst_face);
    for (std::size_t i = 0; i < 3; ++i) event.vertices[i] = mesh_.id(VertexHandle(topology_->face2vertex[3 * k + i]));
  }
  observer_->on_operation(event);
}

StepStatus MeshMover::step() {
  if (done_) return StepStatus::Done;
  const MotionTopology& t = *topology_;
  const double fraction = control_.fraction();
  const double s_try = fraction == 1.0 ? 1.0 : reached_ + fraction * (1.0 - reached_);
  const double step = s_try - reached_;
  if (!(step > 0.0)) {  // no representable progress left: as good as exhausted
    done_ = failed_ = true;
    return StepStatus::Done;
  }
  ++n_attempts_;

  // The boundary at s' (exactly on the prescribed path), the interior by the scheme.
  resolved_.displacement(mesh_, s_try, start_, boundary_);
  const double guess_scale = previous_step_ > 0.0 ? step / previous_step_ : 0.0;
  for (int v : t.boundary_vertices) {
    const std::size_t i = static_cast<std::size_t>(v);
    displacement_[i] = start_[i] + boundary_[i] - current_[i];
  }
  for (int v : t.unknown2vertex) {
    const std::size_t i = static_cast<std::size_t>(v);
    displacement_[i] = previous_[i] * guess_scale;
  }
  solve_interior();
  // The candidate points; the mesh itself changes only if they pass (STYLE rule 2: no do and undo).
  for (int v : t.boundary_vertices) {
    const std::size_t i = static_cast<std::size_t>(v);
    candidate_[i] = start_[i] + boundary_[i];
  }
  for (int v : t.unknown2vertex) {
    const std::size_t i = static_cast<std::size_t>(v);
    candidate_[i] = current_[i] + displacement_[i];
  }
  std::swap(previous_, displacement_);
  previous_step_ = step;

  const Check check = check_attempt();
  if (check.inverted || check.min_sigma < options_.sigma_min_limit) {
    last_refusal_ = check.inverted ? Refusal::Inversion : Refusal::Quality;
    if (!control_.refused(check.inverted, min_sigma_, check.min_sigma)) {
      done_ = failed_ = true;
      emit(Refusal::Exhausted, fraction, s_try, check);
    } else {
      emit(last_refusal_, fraction, s_try, check);
    }
    return StepStatus::Refused;
  }

  reached_ = s_try;
  ++n_substeps_;
  for (int v : t.boundary_vertices) mesh_.set_point(VertexHandle(v), candidate_[static_cast<std::size_t>(v)]);
  for (int v : t.unknown2vertex) mesh_.set_point(VertexHandle(v), candidate_[static_cast<std::size_t>(v)]);
  // Both hold every unmoved vertex at its start position, so swapping keeps them complete.
  std::swap(current_, candidate_);
  for (std::size_t k = 0; k < t.n_faces(); ++k) {
    const std::size_t f = static_cast<std::size_t>(t.faces[k]);
    sigma_min_[f] = attempt_sigma_min_[k];
    sigma_max_[f] = attempt_sigma_max_[k];
  }
  min_sigma_ = check.min_sigma;
  if (options_.move_curves) {
    EVOMESH_ASSERT_MSG(mesh_.curves().size() == start_curves_.size(), "the curves changed during a movement stage");
    for (std::size_t i = 0; i < start_curves_.size(); ++i)
      mesh_.curves()[i] = moved_curve(start_curves_[i], motion_.find(start_curves_[i].tag), reached_);
  }
  emit(Refusal::Applied, fraction, s_try, check);
  control_.accepted();
  if (reached_ == 1.0) {
    done_ = true;
  } else if (control_.over_budget(min_sigma_)) {
    done_ = failed_ = budget_spent_ = true;  // the deformation budget is spent: stop here
  } else if (jacobi_) {
    jacobi_->update_geometry(mesh_);
  } else if (laplace_) {
    laplace_->update_geometry(mesh_);
  } else {
    elastic_->update_geometry(mesh_);
  }
  return StepStatus::Applied;
}

bool MeshMover::run() {
  while (step() != StepStatus::Done) {
  }
  return !failed_;
}

}  // namespace evomesh::core2d
