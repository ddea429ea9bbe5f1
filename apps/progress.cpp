#include "apps/progress.h"

#include <cstdio>

#include <unistd.h>

namespace evomesh::app {

namespace {
constexpr double kFirstAfter = 1.0;    // seconds before the first line
constexpr double kEvery = 0.5;         // seconds between lines
constexpr std::size_t kCheckEvery = 1024;  // operations between looks at the clock
}  // namespace

std::string with_thousands(std::size_t n) {
  std::string digits = std::to_string(n), out;
  for (std::size_t i = 0; i < digits.size(); ++i) {
    if (i > 0 && (digits.size() - i) % 3 == 0) out += ',';
    out += digits[i];
  }
  return out;
}

Progress::Progress(const Args& args, std::string command) : command_(std::move(command)) {
  terminal_ = isatty(2) == 1;
  enabled_ = !args.quiet() && (args.has("progress") || terminal_);
  start_ = last_ = std::chrono::steady_clock::now();
}

void Progress::on_operation(const OperationEvent& event) {
  ++seen_;
  if (event.stage && stage_ != event.stage) stage_ = event.stage;
  if (event.applied()) {
    switch (event.kind) {
      case OperationKind::Insertion: ++insertions_; break;
      case OperationKind::BoundarySplit: ++splits_; break;
      case OperationKind::Collapse: ++collapses_; break;
      case OperationKind::Swap: ++swaps_; break;
      case OperationKind::MoveSubstep: ++moves_; break;
      case OperationKind::Smooth: break;
    }
  }
  if (seen_ % kCheckEvery != 0 && event.kind != OperationKind::MoveSubstep) return;
  const auto now = std::chrono::steady_clock::now();
  // A log file (--progress without a terminal) gets a line every 2 s instead of one rewritten line.
  if (std::chrono::duration<double>(now - start_).count() < kFirstAfter ||
      std::chrono::duration<double>(now - last_).count() < (terminal_ ? kEvery : 4 * kEvery))
    return;
  last_ = now;
  print();
}

void Progress::print() {
  const double elapsed = std::chrono::duration<double>(last_ - start_).count();
  std::string line = "evomesh " + command_ + ": " + (stage_.empty() ? std::string("working") : stage_) + " |";
  auto item = [&](std::size_t n, const char* what) {
    if (n) line += " " + with_thousands(n) + " " + what;
  };
  item(insertions_, "insertions");
  item(splits_, "splits");
  item(collapses_, "collapses");
  item(swaps_, "swaps");
  item(moves_, "move sub-steps");
  char tail[64];
  std::snprintf(tail, sizeof tail, " | %.0fk ops/s | %.1f s", elapsed > 0 ? static_cast<double>(seen_) / elapsed / 1000.0 : 0.0, elapsed);
  line += tail;
  if (terminal_) {
    std::fprintf(stderr, "\r%s\033[K", line.c_str());
    printed_ = true;
  } else {
    std::fprintf(stderr, "%s\n", line.c_str());
  }
  std::fflush(stderr);
}

void Progress::finish() {
  if (!printed_) return;
  std::fprintf(stderr, "\r\033[K");
  std::fflush(stderr);
  printed_ = false;
}

}  // namespace evomesh::app
