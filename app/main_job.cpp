#include "app/main_job.hpp"

#include <filesystem>
#include <functional>

#include <fmt/format.h>

#include "app/data_files.hpp"
#include "app/progress.hpp"
#include "validation/main_job.hpp"
#include "src/io/atomic_file.hpp"

namespace pendular::cli {

void run_main_job(const std::string& folder, int points) {
  io::OutputFolder out(folder, "--out");
  ProgressReporter progress("main job", false);
  const validation::MainJobResult r =
      validation::run_main_job(folder, points, data_file("seed_measurements.csv"), std::ref(progress));
  fmt::print("wrote {} (report.md, report.json, fig3_hgt.png)\n",
             (std::filesystem::path(folder) / "validation").string());
  fmt::print("\n{:<28} {:>18} {:>14} {:>12}\n", "preset", "criterion", "St_c", "e(St=20)");
  for (const validation::SummaryRow& s : r.summary) {
    fmt::print("{:<28} {:>18} {:>14.9f} {:>12.6f}\n", s.preset, s.criterion, s.St_c, s.e_at_20);
  }
  fmt::print(
      "\nwrote {} tables ({} points each, .h5 + .csv), summary.csv/.h5 and e_St_<material>.png to {} "
      "in {:.1f} s\n",
      r.summary.size(), points, folder, r.seconds);
  out.keep();
}

}  // namespace pendular::cli
