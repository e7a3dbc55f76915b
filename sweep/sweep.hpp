#pragma once
/// e(St) tables: a range or list of St (or of impact speeds), solved one by one, and the table
/// with the metadata that says how it was made.
#include <functional>
#include <string>
#include <vector>

#include "sweep/solve.hpp"
#include "src/io/table.hpp"

namespace pendular {

/// Parses "start:stop:count" (count >= 2 points, inclusive; log-spaced if `log`) or a comma
/// list "a,b,c". Every value must be finite and > 0. Throws InputError naming `option`.
std::vector<double> parse_values(const std::string& spec, bool log, const std::string& option);

/// The memory a sweep of `points` solves and its table need [bytes] (the outcomes with their
/// events, the table's columns), to refuse before starting what the machine cannot hold.
double sweep_memory_estimate(std::size_t points);
/// Refuses (InputError naming `option`, the estimate and the limit) a sweep of `points` whose
/// memory would pass half of what this process may use.
void check_sweep_fits(std::size_t points, const std::string& option);

/// Called after each point with (done, total).
using Progress = std::function<void(std::size_t, std::size_t)>;

/// Solves the collision at each impact speed.
std::vector<Outcome> sweep(const Case& c, const std::vector<double>& speeds, SolverKind solver,
                           const Progress& progress = {});

/// The table of a sweep: St, v0, e, outcome and the rest of each Outcome, with metadata (case,
/// model switches, solver and tolerance, summed solver statistics, versions).
io::Table outcome_table(const Case& c, const std::vector<Outcome>& rows, SolverKind solver);

}  // namespace pendular
