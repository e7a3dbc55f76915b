#include "app/progress.hpp"

#include <algorithm>
#include <cstdio>
#include <unistd.h>

#include <fmt/format.h>

namespace pendular::cli {

ProgressReporter::ProgressReporter(std::string label, bool quiet)
    : label_(std::move(label)), quiet_(quiet), terminal_(isatty(fileno(stderr)) != 0) {}

std::string ProgressReporter::time_left(std::size_t done, std::size_t total) const {
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  if (done == 0 || done >= total || elapsed < 1.0) return "";
  const double left = elapsed * static_cast<double>(total - done) / static_cast<double>(done);
  return left < 120.0 ? fmt::format(", ~{:.0f} s left", left) : fmt::format(", ~{:.1f} min left", left / 60.0);
}

void ProgressReporter::operator()(std::size_t done, std::size_t total) {
  if (quiet_ || total < 20) return;
  const auto now = std::chrono::steady_clock::now();
  const double since_last = std::chrono::duration<double>(now - last_line_).count();
  // a run that is over within two seconds needs no progress (nor a line at its end)
  if (!shown_ && std::chrono::duration<double>(now - start_).count() < 2.0) return;
  shown_ = true;
  if (terminal_) {
    if (done != total && since_last < 0.25) return;  // a million points: not a million redraws
    last_line_ = now;
    fmt::print(stderr, "\r{}: {}/{} ({:.0f} %{})   ", label_, done, total, 100.0 * done / total,
               time_left(done, total));
    if (done == total) fmt::print(stderr, "\n");
    return;
  }
  const std::size_t decile = 10 * done / total;
  if (decile > last_decile_ || (since_last >= 10.0 && done < total)) {
    last_decile_ = std::max(last_decile_, decile);
    last_line_ = now;
    fmt::print(stderr, "{}: {}/{} ({:.0f} %{})\n", label_, done, total, 100.0 * done / total, time_left(done, total));
  }
}

}  // namespace pendular::cli
