#include "app/verify.hpp"

#include <algorithm>
#include <cmath>
#include <functional>

#include <fmt/format.h>

#include "app/progress.hpp"
#include "src/io/atomic_file.hpp"
#include "validation/dem_convergence.hpp"

namespace pendular::cli {

void run_verify(const VerifyOptions& options) {
  const validation::DemConvergenceSettings settings{options.presets, options.quick};
  validation::study_presets(settings);  // bad names fail before anything is written
  io::OutputFolder out(options.folder, "--out");
  ProgressReporter progress("verify", false);
  const validation::DemConvergenceResult r = validation::run_dem_convergence(settings, std::ref(progress));
  validation::write_dem_convergence(options.folder, r);

  // a bound that no dt of the grid reaches: below the finest (NaN in verify_summary.csv)
  const double finest = *std::min_element(r.dts.begin(), r.dts.end());
  auto largest = [finest](double dt) {
    return std::isnan(dt) ? fmt::format("< {:g}", finest) : fmt::format("{:g}", dt);
  };
  fmt::print("\n{:<24} {:>16} {:>12} {:>8} {:>6} {:>11} {:>11} {:>12} {:>14}\n", "preset", "criterion", "scheme",
             "St_c", "order", "dt(1e-3)", "dt(1e-6)", "|de|@1e-8", "dominant");
  for (const validation::DemSummaryRow& s : r.summary) {
    fmt::print("{:<24} {:>16} {:>12} {:>8.4f} {:>6.2f} {:>11} {:>11} {:>12.2e} {:>14}\n", s.preset, s.criterion,
               s.scheme, s.St_c, s.order, largest(s.dt_max_1e3), largest(s.dt_max_1e6), s.max_error_at_1e8,
               s.dominant_event);
  }
  fmt::print("\npaper vs film-exit read-out (plain, dt 1e-8 s, stride 1000): largest |difference| {:.2e}\n",
             r.largest_readout_difference());
  fmt::print("wrote verify_runs.csv/.h5, verify_summary.csv, verify_readouts.csv, verify_convergence.csv/.png to {}\n",
             options.folder);
  out.keep();
}

}  // namespace pendular::cli
