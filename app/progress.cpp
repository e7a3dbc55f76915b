#include "app/progress.hpp"

#include <cstdio>
#include <unistd.h>

#include <fmt/format.h>

namespace pendular::cli {

ProgressReporter::ProgressReporter(std::string label, bool quiet)
    : label_(std::move(label)), quiet_(quiet), terminal_(isatty(fileno(stderr)) != 0) {}

void ProgressReporter::operator()(std::size_t done, std::size_t total) {
  if (quiet_ || total < 20) return;
  if (terminal_) {
    fmt::print(stderr, "\r{}: {}/{} ({:.0f} %)", label_, done, total, 100.0 * done / total);
    if (done == total) fmt::print(stderr, "\n");
    return;
  }
  const std::size_t decile = 10 * done / total;
  if (decile > last_decile_) {
    last_decile_ = decile;
    fmt::print(stderr, "{}: {}/{} ({} %)\n", label_, done, total, 10 * decile);
  }
}

}  // namespace pendular::cli
