#pragma once
/// The DEM convergence study (`pendular verify`): the DEM against the CVODE reference for presets
/// x criteria x a spread of St (near St_c included) and dt from 1e-6 to 1e-9 s, both schemes:
/// |e_DEM - e_ref|, observed orders, the event where the error arises, the largest dt keeping
/// |de| <= 1e-3 and <= 1e-6, and the `paper` read-out against `film-exit` at the seed's stride.
///
/// Steps, in order: the presets are checked (a bad name fails before any work); per preset and
/// criterion St_c is found and the reference solved at the spread of St; per scheme the DEM runs
/// over the dt grid (one row per run) and is summarised (order, largest dt, dominant event); the
/// two read-outs are compared near St_c. The result holds rows; write_dem_convergence writes them.
#include <cstddef>
#include <filesystem>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "src/io/row_table.hpp"

namespace pendular::validation {

struct DemConvergenceSettings {
  std::vector<std::string> presets;  ///< empty: the default set (five presets)
  bool quick = false;                ///< dt down to 1e-8 s only (for a fast look)
};

/// One DEM run against the reference.
struct DemRunRow {
  std::string preset, criterion, scheme;
  double St = 0.0, dt = 0.0, e_ref = 0.0, e_dem = 0.0, abs_error = 0.0;
  std::string dominant_event, outcome;
};

/// One preset x criterion x scheme over the dt grid.
struct DemSummaryRow {
  std::string preset, criterion, scheme;
  double St_c = 0.0;
  double order = 0.0;             ///< fitted to the mean |de| over dt <= 1e-7 s
  double dt_max_1e3 = 0.0;        ///< largest dt of the grid with |de| <= 1e-3 there and below
  double dt_max_1e6 = 0.0;        ///< the same for 1e-6
  double max_error_at_1e8 = 0.0;  ///< largest |de| at dt = 1e-8 s
  std::string dominant_event;     ///< the most frequent at dt = 1e-8 s
};

/// The paper read-out against film-exit at one St (plain scheme, dt = 1e-8 s, stride 1000).
struct ReadoutRow {
  std::string preset, criterion;
  double St = 0.0, e_paper = 0.0, e_film_exit = 0.0, difference = 0.0;
  std::string outcome_paper, outcome_film_exit;
};

const io::RowSchema<DemRunRow>& dem_run_schema();
const io::RowSchema<DemSummaryRow>& dem_summary_schema();
const io::RowSchema<ReadoutRow>& readout_schema();

struct DemConvergenceResult {
  std::vector<double> dts;  ///< the dt grid, coarsest first [s]
  std::vector<DemRunRow> runs;
  std::vector<DemSummaryRow> summary;
  std::vector<ReadoutRow> readouts;
  /// Mean |de| over St per dt, keyed "preset/criterion/scheme" (the plot's columns, in key order).
  std::map<std::string, std::vector<double>> curves;
  /// The largest |e_paper - e_film_exit| over the read-out rows.
  [[nodiscard]] double largest_readout_difference() const;
};

/// Progress after each preset x criterion: (done, total).
using StudyProgress = std::function<void(std::size_t done, std::size_t total)>;

/// The presets the study runs: settings.presets, or the default set when empty. Throws
/// InputError naming the first unknown one (callers check before they create anything).
std::vector<std::string> study_presets(const DemConvergenceSettings& settings);

/// Runs the study. Throws InputError for an unknown preset before any solve.
DemConvergenceResult run_dem_convergence(const DemConvergenceSettings& settings, const StudyProgress& progress = {});

/// Writes verify_runs.csv/.h5, verify_summary.csv, verify_readouts.csv, verify_convergence.csv,
/// its gnuplot script and (gnuplot installed) verify_convergence.png into `folder`, created if
/// needed.
void write_dem_convergence(const std::filesystem::path& folder, const DemConvergenceResult& result);

/// Least-squares slope of log(error) against log(dt), over the points with an error above the
/// reference's own accuracy (1e-10); NaN with fewer than two such points.
double fitted_order(const std::vector<double>& dts, const std::vector<double>& errors);

/// Largest dt of the grid (coarsest first) such that the error stays within `bound` there and at
/// every finer dt; NaN if none.
double largest_dt(const std::vector<double>& dts, const std::vector<double>& worst, double bound);

}  // namespace pendular::validation
