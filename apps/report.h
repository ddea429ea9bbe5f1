// The JSON report every command writes with --report FILE:
//   {"ok": true, "initial": INFO, "final": INFO, "counts": {...}, "stage_seconds": {...}}
// INFO being the keys of `evomesh info --json` (io/mesh_info.h). `--report -` writes it to standard
// output: main() then sends everything else the command prints there to standard error
// (reserve_stdout_for_report), so that `evomesh refine a.msh b.msh --report - | jq .` works.
#pragma once

#include "io/json.h"
#include "io/mesh_info.h"
#include "apps/output_files.h"

#include <chrono>
#include <string>

namespace evomesh::app {

/// The number of ranks of this run (1 without MPI: apps/distributed_run.h).
int partitions_in_run();

class Report {
public:
  /// Every report says how many ranks made it ("partitions") and, once the final mesh is set, how
  /// many elements each held at the end ("partition_elements": one entry in a serial run).
  Report() : root_(Json::object()) {
    root_["ok"] = true;
    root_["partitions"] = partitions_in_run();
  }
  void set_initial(const MeshInfo& info) { root_["initial"] = info.to_json(); }
  void set_final(const MeshInfo& info) {
    root_["final"] = info.to_json();
    if (!root_.find("partition_elements")) root_["partition_elements"].push_back(info.elements);
  }
  void count(const std::string& name, std::size_t n) { root_["counts"][name] = n; }
  void seconds(const std::string& stage, double s) { root_["stage_seconds"][stage] = s; }
  Json& root() { return root_; }
  /// Stages the report for `path` in `outputs` (apps/output_files.h: renamed into place when the whole
  /// run succeeded) when `path` is not empty; "-": standard output, at the same moment.
  void write(OutputFiles& outputs, const std::string& path) const;

private:
  Json root_;
};

/// From here on, what the command prints on standard output goes to standard error, and
/// write_standard_report writes to the original standard output.
void reserve_stdout_for_report();
/// `text` to the original standard output (the report of "--report -"); InputError when it cannot.
void write_standard_report(const std::string& text);

/// Seconds since `start`.
inline double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace evomesh::app
