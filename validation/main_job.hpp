#pragma once
/// The main job: for every preset, with the glass-transition criterion (P_gt = 9 MPa) and with
/// the constant criterion (h_min = the preset's roughness), the e(St) table over St 0.5-20 and
/// St_c, written to a folder as HDF5 + CSV, a plot of e(St) per material, the summary table of
/// St_c per preset and criterion, and the validation report in folder/validation.
#include <cstddef>
#include <functional>
#include <string>
#include <vector>

namespace pendular::validation {

/// One preset under one criterion: a row of summary.csv.
struct SummaryRow {
  std::string preset, criterion;
  double St_c = 0.0, e_at_20 = 0.0, glass_transition_pressure = 0.0, roughness = 0.0, solves = 0.0;
};

struct MainJobResult {
  std::vector<SummaryRow> summary;
  double seconds = 0.0;  ///< wall time of the whole job
};

/// Runs the job into `folder` with `points` values of St per table; the validation report reads
/// the seed's measurements from `measurements_csv`. `progress(done, total)` after each table.
MainJobResult run_main_job(const std::string& folder, int points, const std::string& measurements_csv,
                           const std::function<void(std::size_t, std::size_t)>& progress);

}  // namespace pendular::validation
