// The JSON report every command writes with --report FILE:
//   {"ok": true, "initial": INFO, "final": INFO, "counts": {...}, "stage_seconds": {...}}
// INFO being the keys of `evomesh info --json` (io/mesh_info.h).
#pragma once

#include "io/json.h"
#include "io/mesh_info.h"

#include <chrono>
#include <string>

namespace evomesh::app {

class Report {
public:
  Report() : root_(Json::object()) { root_["ok"] = true; }
  void set_initial(const MeshInfo& info) { root_["initial"] = info.to_json(); }
  void set_final(const MeshInfo& info) { root_["final"] = info.to_json(); }
  void count(const std::string& name, std::size_t n) { root_["counts"][name] = n; }
  void seconds(const std::string& stage, double s) { root_["stage_seconds"][stage] = s; }
  Json& root() { return root_; }
  /// Writes the report (temporary + rename) when `path` is not empty.
  void write(const std::string& path) const;

private:
  Json root_;
};

/// Seconds since `start`.
inline double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace evomesh::app
