#pragma once
/// Another integrator's e against the reference: a results file of (St or v0, e[, dt][, label])
/// rows, the reference solver's e for each on the case, the error per row, and where several time
/// steps share an impact the observed order of convergence, |error| = C dt^p fitted in log-log.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "src/case.hpp"

namespace pendular::validation {

/// The smallest |error| an order fit uses: ten times the reference's own accuracy in e (about
/// 1e-10, docs/reference-solver.md). Below it the error is the reference's as much as the
/// integrator's, and is listed but not fitted.
inline constexpr double kResolvableError = 1e-9;

struct ResultRow {
  int line = 0;              ///< in the results file
  std::optional<double> St;  ///< as given (else v0 was)
  double v0 = 0.0;           ///< [m/s]
  double e = 0.0;            ///< the integrator's
  std::optional<double> dt;  ///< its time step [s], if given
  std::string label;         ///< its label, if given
  double e_reference = 0.0;  ///< the reference solver's on the case
  double error = 0.0;        ///< e - e_reference
  std::string outcome;       ///< the reference's: rebound | agglomerated
};

/// The observed order at one impact (and label): |error| = C dt^p by least squares in log-log
/// (GSL's gsl_fit_linear) on the rows with |error| >= kResolvableError.
struct OrderFit {
  std::optional<double> St;
  double v0 = 0.0;
  std::string label;
  double order = 0.0;
  double order_se = 0.0;            ///< from the scatter about the line; NaN with two points
  double constant = 0.0;            ///< C
  std::vector<double> dts, errors;  ///< every row of the group, finest first
  int points_fitted = 0;
};

struct Comparison {
  std::vector<ResultRow> rows;
  std::vector<OrderFit> orders;  ///< groups with two time steps or more (order NaN: too few resolvable errors)
  double max_abs_error = 0.0;
  int max_line = 0;  ///< the line of the largest |error|
};

/// Reads the results file: a header with `St` or `v0` (both, as in a `pendular table` file: v0 is
/// solved and St must agree with it to 1e-9), `e`, and optionally `dt` and
/// `label` (other columns are ignored); `#` comments. InputError names the file, line, column and
/// value for anything missing or out of range (the impact speed through validate_impact_speed).
std::vector<ResultRow> read_results(const std::string& path, const Case& c);

/// The reference's e for each row (one solve per distinct impact), the errors and the orders.
Comparison compare_with_reference(const Case& c, std::vector<ResultRow> rows);

/// The comparison as `compare --json` prints it (rows, max_abs_error, orders, the case, the build).
nlohmann::json comparison_json(const Case& c, const Comparison& r, const std::string& data_path);

/// compare.csv (every row) and, with time steps, compare_error.png: |error| against dt, log-log,
/// one series per impact with its fitted line (compare_error.gp and compare_error.dat beside it).
void write_comparison_plot(const std::filesystem::path& folder, const Comparison& r, const nlohmann::json& metadata);

}  // namespace pendular::validation
