#include "viewer/model3d.h"

#include "core3d/box_mesh.h"
#include "core3d/length_density.h"
#include "core3d/tet_mesher.h"

#include <algorithm>

namespace evomesh::viewer {

Enrichment3DDriver::Enrichment3DDriver(App& app, core3d::TetMesh& mesh, const core3d::EnrichmentOptions& options, OperationObserver* observer)
    : app_(app), mesh_(mesh), enricher_(mesh, options, observer, "enrich") {}

StepStatus Enrichment3DDriver::step() {
  if (done_) return StepStatus::Done;
  const bool refining = !enricher_.removing_slivers();
  const StepStatus s = enricher_.step();
  // The Enricher crosses into sliver removal within the call that finds its queue empty.
  if (refining && enricher_.removing_slivers()) ++stages_ended_;
  if (s == StepStatus::Done) {
    ++stages_ended_;
    done_ = true;
    mesh_.compact();
    app_.record_cycle_stat(mesh_, 1);
  }
  return s;
}

std::string Enrichment3DDriver::stage_name() const {
  if (done_) return "done";
  return enricher_.removing_slivers() ? "sliver" : "enrich";
}

// --- the 3D dynamic cycle -----------------------------------------------------------------------

DynamicCycle3DDriver::DynamicCycle3DDriver(App& app, core3d::TetMesh& mesh, const BoundaryMotion& motion, int n_cycles, double size,
                                           std::map<int, double> tag_size, OperationObserver* observer)
    : app_(app), mesh_(mesh), motion_(motion), n_cycles_(n_cycles), size_(size), tag_size_(std::move(tag_size)), observer_(observer),
      scheme_(app.params.scheme) {}

std::size_t DynamicCycle3DDriver::KeyHash::operator()(const std::array<std::int64_t, 4>& k) const {
  std::size_t h = 1469598103934665603ull;
  for (std::int64_t x : k) h = (h ^ static_cast<std::size_t>(x)) * 1099511628211ull;
  return h;
}

std::array<std::int64_t, 4> DynamicCycle3DDriver::key(int t) const {
  const std::array<int, 4>& tv = mesh_.tet(t);
  std::array<std::int64_t, 4> k{{mesh_.id(tv[0]), mesh_.id(tv[1]), mesh_.id(tv[2]), mesh_.id(tv[3])}};
  std::sort(k.begin(), k.end());
  return k;
}

StepStatus DynamicCycle3DDriver::step() {
  ++version_;
  while (!failed_ && cycle_ < n_cycles_) {
    if (!current_) {
      const DynamicCycleOptions<core3d::TetMesh> o = dynamic_cycle_options_3d(app_.params, size_, tag_size_);
      scheme_ = o.motion.scheme;
      current_ = std::make_unique<DynamicCycle<core3d::TetMesh>>(mesh_, motion_, 1, o, observer_, this);
    }
    // The mover is dropped within the call that ends the move: keep its sigma_min before each step
    // (only sub-steps change it, and they are far dearer than this copy).
    if (const auto* m = current_->mover()) move_sigma_ = m->sigma_min();
    const StepStatus s = current_->step();
    if (s != StepStatus::Done) return s;
    records_.insert(records_.end(), current_->records().begin(), current_->records().end());
    records_.back().cycle = cycle_ + 1;
    if (current_->failed()) {
      failed_ = true;
      break;
    }
    current_.reset();
    // Stop at the boundary between two cycles (this call made no attempt): the next cycle is built
    // by the next call, with the parameters of that moment.
    if (++cycle_ < n_cycles_) return StepStatus::Applied;
  }
  return StepStatus::Done;
}

std::string DynamicCycle3DDriver::stage_name() const {
  if (failed_) return "failed";
  if (cycle_ >= n_cycles_) return "done";
  return current_ ? to_string(current_->stage()) : to_string(CycleStage::Move);
}

void DynamicCycle3DDriver::on_stage_end(int, CycleStage stage, const core3d::TetMesh& mesh) {
  ++stages_ended_;
  if (stage == CycleStage::Move) {
    // the connectivity is still the move's: slot t of move_sigma_ is tetrahedron t
    kept_sigma_.clear();
    for (int t = 0; t < static_cast<int>(mesh.n_tet_slots()) && t < static_cast<int>(move_sigma_.size()); ++t)
      if (!mesh.is_deleted(t)) kept_sigma_[key(t)] = move_sigma_[static_cast<std::size_t>(t)];
    slot_version_ = -1;
  }
  if (stage == CycleStage::Enrich) {
    // a further round of the same cycle replaces the entry of its previous round
    if (!app_.per_cycle.empty() && app_.per_cycle.back().cycle == cycle_ + 1) app_.per_cycle.pop_back();
    app_.record_cycle_stat(mesh, cycle_ + 1);
  }
}

const std::vector<double>* DynamicCycle3DDriver::sigma_min() const {
  if (current_ && current_->mover()) return &current_->mover()->sigma_min();
  if (kept_sigma_.empty()) return nullptr;
  if (slot_version_ != version_) {
    slot_sigma_.assign(mesh_.n_tet_slots(), 1.0);
    for (int t = 0; t < static_cast<int>(mesh_.n_tet_slots()); ++t) {
      if (mesh_.is_deleted(t)) continue;
      const auto it = kept_sigma_.find(key(t));
      if (it != kept_sigma_.end()) slot_sigma_[static_cast<std::size_t>(t)] = it->second;
    }
    slot_version_ = version_;
  }
  return &slot_sigma_;
}

DynamicCycleOptions<core3d::TetMesh> dynamic_cycle_options_3d(const Parameters& params, double size, const std::map<int, double>& tag_size) {
  DynamicCycleOptions<core3d::TetMesh> o;
  o.motion.scheme = params.scheme;
  o.motion.jacobi.relaxation = params.jacobi_eps;
  o.motion.elastic.poisson_ratio = params.elastic_nu;
  o.coarsen_sigma = params.coarsen_sigma;
  o.coarsen_angle_deg = params.coarsen_dihedral_deg;
  o.size = size;
  o.tag_size = tag_size;
  return o;
}

std::map<int, double> sphere_in_box_tag_size(const Parameters& params) { return {{4, 0.4 * params.sphere_h}}; }

core3d::TetMesh make_sphere_in_box(const Parameters& params) {
  core3d::MesherOptions mesher(params.sphere_h, params.sphere_h);
  mesher.tag_size = sphere_in_box_tag_size(params);
  mesher.rho_from_boundary = true;
  return core3d::mesh_domain(core3d::builtin_domain("sphere-in-box"), mesher);
}

core3d::EnrichmentOptions enrichment_options_3d(const Parameters& params) {
  core3d::EnrichmentOptions o;
  o.max_radius_edge = params.max_radius_edge;
  o.sliver.max_dihedral_deg = params.sliver_max_dihedral;
  o.sliver.min_dihedral_deg = params.sliver_min_dihedral;
  return o;
}

core3d::TetMesh make_box3d(const Parameters& params) {
  core3d::BoxOptions box;
  box.nx = box.ny = box.nz = params.box_cells;
  core3d::TetMesh mesh = core3d::make_box_mesh(box);
  set_uniform_density(mesh, params.box_rho);
  return mesh;
}

void prepare_file_rho_3d(core3d::TetMesh& mesh, const Parameters& params) {
  if (mesh.has_rho()) return;
  compute_boundary_density(mesh);
  for (int v = 0; v < static_cast<int>(mesh.n_vertices()); ++v) mesh.set_rho(v, params.file_rho_scale_3d * mesh.rho(v));
}

}  // namespace evomesh::viewer
