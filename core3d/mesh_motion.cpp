#include "core3d/mesh_motion.h"

#include "common/deformation.h"
#include "common/error.h"
#include "common/predicates.h"

#include <Eigen/Core>

#include <algorithm>
#include <limits>
#include <utility>

namespace evomesh::core3d {

namespace {

// The edge matrix of eq (14) at corner 0, T = (x1 - x0, x2 - x0, x3 - x0), row-major.
std::array<double, 9> edge_matrix(const Point3& a, const Point3& b, const Point3& c, const Point3& d) {
  return {b[0] - a[0], c[0] - a[0], d[0] - a[0], b[1] - a[1], c[1] - a[1], d[1] - a[1], b[2] - a[2], c[2] - a[2], d[2] - a[2]};
}

}  // namespace

MeshMover::MeshMover(TetMesh& mesh, const BoundaryMotion& motion, const MeshMotionOptions& options,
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
  start_ = mesh.points();
  current_ = start_;
  candidate_ = start_;
  start_surfaces_ = mesh.surfaces();
  reference_inverse_.resize(t.n_tets());
  for (std::size_t k = 0; k < t.n_tets(); ++k) {
    const int* v = &t.tet2vertex[4 * k];
    const std::array<double, 9> m = edge_matrix(start_[static_cast<std::size_t>(v[0])], start_[static_cast<std::size_t>(v[1])],
                                                start_[static_cast<std::size_t>(v[2])], start_[static_cast<std::size_t>(v[3])]);
    // T^{-1} = adj(T) / det T for eq (17).
    const double c00 = m[4] * m[8] - m[5] * m[7], c01 = m[5] * m[6] - m[3] * m[8], c02 = m[3] * m[7] - m[4] * m[6];
    const double det = m[0] * c00 + m[1] * c01 + m[2] * c02;
    EVOMESH_ASSERT_MSG(det > 0.0, "the mesh must be valid at the start of a movement stage");
    const double f = 1.0 / det;
    reference_inverse_[k] = {c00 * f, (m[2] * m[7] - m[1] * m[8]) * f, (m[1] * m[5] - m[2] * m[4]) * f,
                             c01 * f, (m[0] * m[8] - m[2] * m[6]) * f, (m[2] * m[3] - m[0] * m[5]) * f,
                             c02 * f, (m[1] * m[6] - m[0] * m[7]) * f, (m[0] * m[4] - m[1] * m[3]) * f};
  }
  sigma_min_.assign(mesh.n_tet_slots(), 1.0);
  sigma_max_.assign(mesh.n_tet_slots(), 1.0);
  attempt_sigma_min_.assign(t.n_tets(), 1.0);
  attempt_sigma_max_.assign(t.n_tets(), 1.0);
  boundary_.assign(mesh.n_vertices(), Point3{0, 0, 0});
  displacement_.assign(mesh.n_vertices(), Point3{0, 0, 0});
  previous_.assign(mesh.n_vertices(), Point3{0, 0, 0});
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
  const std::vector<Point3>& points = candidate_;
  Check check;
  check.min_sigma = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < t.n_tets(); ++k) {
    const int* v = &t.tet2vertex[4 * k];
    const Point3& a = points[static_cast<std::size_t>(v[0])];
    const Point3& b = points[static_cast<std::size_t>(v[1])];
    const Point3& c = points[static_cast<std::size_t>(v[2])];
    const Point3& d = points[static_cast<std::size_t>(v[3])];
    if (orient3d(a.data(), b.data(), c.data(), d.data()) != Orientation::Positive) {
      // Decided exactly (STYLE rule 10); the attempt is refused, nothing else is needed.
      check.inverted = true;
      check.min_sigma = 0.0;
      check.worst_tet = static_cast<int>(k);
      return check;
    }
    // eq (17): A = T~ T^{-1}, T~ the moved edge matrix.
    const std::array<double, 9> m = edge_matrix(a, b, c, d);
    const std::array<double, 9>& inverse = reference_inverse_[k];
    Eigen::Matrix3d A;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        A(i, j) = m[static_cast<std::size_t>(3 * i)] * inverse[static_cast<std::size_t>(j)] +
                  m[static_cast<std::size_t>(3 * i + 1)] * inverse[static_cast<std::size_t>(3 + j)] +
                  m[static_cast<std::size_t>(3 * i + 2)] * inverse[static_cast<std::size_t>(6 + j)];
    const SingularValues sv = singular_values(A);
    attempt_sigma_min_[k] = sv.sigma_min;
    attempt_sigma_max_[k] = sv.sigma_max;
    if (sv.sigma_min < check.min_sigma) {
      check.min_sigma = sv.sigma_min;
      check.worst_tet = static_cast<int>(k);
    }
  }
  if (t.n_tets() == 0) check.min_sigma = 1.0;
  return check;
}

void MeshMover::emit(Refusal refusal, double fraction, double s_try, const Check& check) {
  if (observer_ == nullptr) return;
  OperationEvent event;
  event.kind = OperationKind::MoveSubstep;
  event.refusal = refusal;
  event.stage = "move";
  event.point = {{fraction, s_try, check.min_sigma}};
  if (refusal != Refusal::Applied && check.worst_tet >= 0) {
    const std::size_t k = static_cast<std::size_t>(check.worst_tet);
    for (std::size_t i = 0; i < 4; ++i) event.vertices[i] = mesh_.id(topology_->tet2vertex[4 * k + i]);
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
  for (int v : t.boundary_vertices) mesh_.set_point(v, candidate_[static_cast<std::size_t>(v)]);
  for (int v : t.unknown2vertex) mesh_.set_point(v, candidate_[static_cast<std::size_t>(v)]);
  // Both hold every unmoved vertex at its start position, so swapping keeps them complete.
  std::swap(current_, candidate_);
  for (std::size_t k = 0; k < t.n_tets(); ++k) {
    const std::size_t slot = static_cast<std::size_t>(t.tets[k]);
    sigma_min_[slot] = attempt_sigma_min_[k];
    sigma_max_[slot] = attempt_sigma_max_[k];
  }
  min_sigma_ = check.min_sigma;
  if (options_.move_curves)
    for (const auto& [tag, shape] : start_surfaces_) mesh_.set_surface(tag, moved_surface(shape, motion_.find(tag), reached_));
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

}  // namespace evomesh::core3d
