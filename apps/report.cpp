#include "apps/report.h"

#include "common/error.h"

#include <cerrno>
#include <cstring>

#include <cstdio>
#include <iostream>
#include <stdexcept>

#include <unistd.h>

namespace evomesh::app {

namespace {
int report_fd = 1;  // where "-" writes: the original standard output
}  // namespace

void reserve_stdout_for_report() {
  std::cout.flush();
  std::fflush(stdout);
  const int saved = dup(1);
  if (saved < 0 || dup2(2, 1) < 0) throw std::runtime_error("--report -: cannot keep standard output for the report");
  report_fd = saved;
}

void write_standard_report(const std::string& text) {
  std::cout.flush();
  std::fflush(stdout);
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::write(report_fd, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) throw InputError("standard output", 0, std::string("--report -: cannot write the report: ") + std::strerror(n < 0 ? errno : EIO));
    done += static_cast<std::size_t>(n);
  }
}

void Report::write(OutputFiles& outputs, const std::string& path) const {
  if (path.empty()) return;
  outputs.write_text(path, root_.dump() + "\n");
}

}  // namespace evomesh::app
