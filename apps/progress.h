// Progress of a long command on standard error: the core reports every operation it tries as an
// OperationEvent (common/operation_log.h); this observer counts them and, at most twice a second
// and only once the command has run for a second, rewrites one status line:
//     evomesh refine: enrich | 412,340 insertions 3,120 splits 15,002 collapses | 131k ops/s | 3.1 s
// It prints when standard error is a terminal, or always with --progress (to a file or pipe: a
// plain line every 2 s); never with --quiet. The terminal's line is cleared when the command ends
// (finish()), so what follows prints on a clean line.
#pragma once

#include "apps/args.h"
#include "common/operation_log.h"

#include <chrono>
#include <cstddef>
#include <string>

namespace evomesh::app {

class Progress : public OperationObserver {
public:
  /// `command` names the command in the line; enabled per the rule above.
  Progress(const Args& args, std::string command);
  ~Progress() override { finish(); }
  bool enabled() const { return enabled_; }
  void on_operation(const OperationEvent& event) override;
  /// Clears the line (idempotent).
  void finish();
  /// The observer to hand to the core: this when enabled, else nullptr (no cost per operation).
  OperationObserver* observer() { return enabled_ ? this : nullptr; }

private:
  void print();
  bool enabled_ = false;
  bool printed_ = false;
  bool terminal_ = false;
  std::string command_;
  std::string stage_;
  std::size_t seen_ = 0, insertions_ = 0, splits_ = 0, collapses_ = 0, swaps_ = 0, moves_ = 0;
  std::chrono::steady_clock::time_point start_, last_;
};

/// 1234567 -> "1,234,567".
std::string with_thousands(std::size_t n);

}  // namespace evomesh::app
