// What a validity checker returns (core2d/check.h for triangles, core3d/check.h for tetrahedra).
//
// Problems are returned, not thrown: each names the element or vertex (by stable id) and what is
// wrong; the report of a valid mesh is empty. A checker stops collecting after its first few dozen
// problems (a broken mesh can have millions; the first ones tell).
#pragma once

#include <string>
#include <vector>

namespace evomesh {

struct CheckReport {
  std::vector<std::string> problems;
  bool ok() const { return problems.empty(); }
  /// All problems on one line each, for test failure messages.
  std::string to_string() const {
    std::string s;
    for (const std::string& p : problems) s += p + "\n";
    return s;
  }
};

}  // namespace evomesh
