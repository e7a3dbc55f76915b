#pragma once
/// What a caller asks of a solve, checked the same way for the command line and the library: the
/// DEM's options applied to a case, the impact speed from a Stokes number or a speed, the DEM step
/// against the contact it must resolve, and a table's list of impact speeds.
#include <optional>
#include <string>
#include <vector>

#include "src/capabilities.hpp"
#include "src/case.hpp"

namespace pendular {

/// The DEM options of `collide`, `table` and `critical` (--dt, --stride, --readout, --scheme);
/// an unset one keeps the case's value.
struct DemOptions {
  std::optional<double> dt;            ///< time step [s]
  std::optional<long> stride;          ///< output stride [steps]
  std::optional<std::string> readout;  ///< "paper" | "film-exit"
  std::optional<std::string> scheme;   ///< "plain" | "event-aware"
  [[nodiscard]] bool any() const noexcept { return dt || stride || readout || scheme; }
};

/// The case with the DEM options applied and the case's time limit as the DEM's end time,
/// validated. An option given for another solver than `dem` would do nothing and is refused
/// (InputError naming it), as is a readout or scheme that does not exist.
Case apply_dem_options(Case c, const DemOptions& options, SolverKind solver);

/// The range of an impact speed, for the options' help: what validate_impact_speed allows.
inline constexpr const char* kImpactSpeedHelp =
    "impact speed [m/s], 1e-6 to 100 and below the speed whose dry Hertz overlap would pass 5 % of r* "
    "(a refusal names it)";

/// The input that gave an impact speed, for messages: "--v0 = 3" or "--St = 5 (v0 = 0.3 m/s)".
std::string speed_source(bool from_St, double value, double v0);

/// Exactly one of St / v0, finite and > 0, giving an impact speed the model holds for
/// (validate_impact_speed); InputError naming --St / --v0 otherwise.
double impact_speed_from(const Case& c, const std::optional<double>& St, const std::optional<double>& v0);

/// The impact speeds of a table given as Stokes numbers (`from_St`) or speeds, each checked by
/// validate_impact_speed; InputError names the option and the value.
std::vector<double> impact_speeds(const Case& c, std::vector<double> values, bool from_St);

/// The fixed-step DEM must resolve the contact: at least 10 steps in the Hertz contact time of
/// the fastest impact (a wet impact's contact is slower, so this is the shortest). InputError
/// naming --dt otherwise; nothing for other solvers or an instantaneous contact.
void check_dem_step(const Case& c, SolverKind solver, double fastest_v0);

/// The relative accuracy asked of St_c (--rel-tol): 1e-15 to 1e-2; InputError otherwise.
void check_critical_tolerance(double rel_tol);

}  // namespace pendular
