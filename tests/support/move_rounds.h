// The deformation budget of the dynamic cycle, seen from outside (common/dynamic_cycle.h, section 8):
// a round's move stops once an accepted sub-step's smallest sigma_min falls below
// motion.budget_sigma, the rest of the cycle's motion going to a further round. The same rule holds
// in 2D and 3D; one recorder and one check serve both.
//
// check_cycle_spends_budget runs a cycle and holds every round to that rule.
//
// MoveRounds is the cycle's observer AND its listener: it keeps the MoveSubstep events of the move
// stage (the mover emits one per attempt, applied or refused: point = {fraction, s_try, the
// attempt's smallest sigma_min}) and closes a round at the end of every move stage.
#pragma once

#include "common/cycle_stage.h"
#include "common/dynamic_cycle.h"
#include "common/operation_log.h"

#include <catch2/catch.hpp>

#include <cstddef>
#include <string>
#include <vector>

namespace evomesh_test {

template <class Mesh>
struct MoveRounds : evomesh::OperationObserver, evomesh::CycleListener<Mesh> {
  std::vector<std::vector<evomesh::OperationEvent>> rounds;  // the MoveSubstep events of each round
  std::vector<evomesh::OperationEvent> current;
  evomesh::CycleListener<Mesh>* next = nullptr;  // another listener, told every stage end after us

  void on_operation(const evomesh::OperationEvent& event) override {
    if (event.kind == evomesh::OperationKind::MoveSubstep) current.push_back(event);
  }
  void on_stage_end(int cycle, evomesh::CycleStage stage, const Mesh& mesh) override {
    if (stage == evomesh::CycleStage::Move) {
      rounds.push_back(current);
      current.clear();
    }
    if (next) next->on_stage_end(cycle, stage, mesh);
  }
};

struct BudgetRounds {
  std::size_t rounds = 0;         // move stages seen
  std::size_t stopped_short = 0;  // rounds whose move did not reach the end of its motion
  std::string violation;          // the first round that breaks the rule, "" when none does
};

/// Checks every round `recorded` heard from `cycle` against the cycle's budget
/// (options().motion.budget_sigma) and monitor limit (sigma_min_limit): a round that went all the
/// way ends on an applied sub-step at s = 1; one that stopped short ends on an APPLIED sub-step (not
/// a refusal) whose sigma_min is below the budget and at least the limit; every applied sub-step
/// before a round's last stays within the budget (sigma_min >= budget: the stage goes on only then).
/// The rounds are as many as the cycle's records count.
template <class Mesh>
BudgetRounds check_budget_rounds(const MoveRounds<Mesh>& recorded, const evomesh::DynamicCycle<Mesh>& cycle) {
  const double budget = cycle.options().motion.budget_sigma, limit = cycle.options().motion.sigma_min_limit;
  BudgetRounds out;
  out.rounds = recorded.rounds.size();
  std::size_t counted = 0;
  for (const evomesh::CycleRecord& r : cycle.records()) counted += static_cast<std::size_t>(r.rounds);
  if (counted != out.rounds) {
    out.violation = std::to_string(out.rounds) + " move stages heard, the records count " + std::to_string(counted) + " rounds";
    return out;
  }
  for (std::size_t r = 0; r < recorded.rounds.size(); ++r) {
    const std::vector<evomesh::OperationEvent>& events = recorded.rounds[r];
    const std::string round = "round " + std::to_string(r + 1) + ": ";
    if (events.empty()) {
      out.violation = round + "no sub-step";
      return out;
    }
    for (std::size_t k = 0; k + 1 < events.size(); ++k)
      if (events[k].applied() && events[k].point[2] < budget) {
        out.violation = round + "sub-step " + std::to_string(k) + " went on past sigma_min " + std::to_string(events[k].point[2]);
        return out;
      }
    const evomesh::OperationEvent& last = events.back();
    if (last.applied() && last.point[1] == 1.0) continue;
    ++out.stopped_short;
    if (!last.applied()) {
      out.violation = round + "stopped short on a refusal (" + std::string(evomesh::to_string(last.refusal)) + ")";
      return out;
    }
    if (!(last.point[2] < budget && last.point[2] >= limit)) {
      out.violation = round + "stopped short at s = " + std::to_string(last.point[1]) + " with sigma_min " + std::to_string(last.point[2]);
      return out;
    }
  }
  return out;
}

/// Runs `n_cycles` cycles of `motion` on `mesh` (telling `listener`, when given, every stage end) and
/// checks: the cycle completes, no round breaks the budget rule (check_budget_rounds), and at least
/// one round stopped short, i.e. the budget was spent, not merely set.
template <class Mesh>
void check_cycle_spends_budget(Mesh& mesh, const evomesh::BoundaryMotion& motion, int n_cycles,
                               const evomesh::DynamicCycleOptions<Mesh>& options, evomesh::CycleListener<Mesh>* listener) {
  MoveRounds<Mesh> rounds;
  rounds.next = listener;
  evomesh::DynamicCycle<Mesh> cycle(mesh, motion, n_cycles, options, &rounds, &rounds);
  REQUIRE(cycle.run());
  const BudgetRounds budget = check_budget_rounds(rounds, cycle);
  INFO(budget.rounds << " rounds in " << cycle.records().size() << " cycles, " << budget.stopped_short << " of them stopped short");
  CHECK(budget.violation == "");
  CHECK(budget.stopped_short > 0);
}

}  // namespace evomesh_test
