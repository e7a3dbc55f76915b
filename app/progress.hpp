#pragma once
/// Progress of long runs on stderr (stdout stays clean for --json): a rewritten line on a
/// terminal (at most 4 times a second), a line every 10 % or every 10 s otherwise, each with an
/// estimate of the time left (the elapsed time scaled by the share still to do); nothing for the
/// first two seconds.
#include <chrono>
#include <cstddef>
#include <string>

namespace pendular::cli {

class ProgressReporter {
 public:
  ProgressReporter(std::string label, bool quiet);
  void operator()(std::size_t done, std::size_t total);

 private:
  std::string label_;
  bool quiet_;
  bool terminal_;
  std::size_t last_decile_ = 0;
  bool shown_ = false;  ///< a line was printed (the first after two seconds)
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
  std::chrono::steady_clock::time_point last_line_ = start_;
  [[nodiscard]] std::string time_left(std::size_t done, std::size_t total) const;
};

}  // namespace pendular::cli
