#pragma once
/// Measured collisions in long-form CSV: one row per collision, SI units, with the
/// header names exactly
///   series, radius, density, youngs_modulus, poisson_ratio, restitution_dry, viscosity,
///   film_thickness, roughness, v0, v0_sigma, e, e_sigma
/// (any order; `#` lines are comments; the two sigma columns are standard errors and may be
/// empty), and optionally the liquid bridge's data (the capillary, bridge-stretch and
/// liquid-inertia effects use them)
///   surface_tension [N/m], liquid_density [kg/m^3], contact_angle [rad],
///   bridge_volume [-] (c_V: the bridge's volume in units of pi r* h0^2, the film in the wetted cap),
/// each defaulting, where the column is absent or the cell empty, to the default case's value; and
///   e_error: how e's error relates to v0's (ErrorModel: `ratio`, the default, or `independent`).
/// Every row carries its whole case, so series with different spheres and films mix.
#include <string>
#include <vector>

#include "src/case.hpp"

namespace pendular::validation {

/// How a point's e error relates to its v0 error. `ratio`: e = v_f / v0 from tracked speeds that
/// share the v0 measurement, so the two errors are correlated (the covariance term of e's
/// variance); `independent`: e measured apart from v0 (e.g. from rebound heights), uncorrelated.
enum class ErrorModel { ratio, independent };
/// "ratio" | "independent"; InputError naming `field` otherwise.
ErrorModel parse_error_model(const std::string& text, const std::string& field);
std::string to_string(ErrorModel m);

struct Measurement {
  std::string series;
  Case collision;         ///< both spheres from the row; model switches from the default case
  double v0 = 0.0;        ///< [m/s]
  double v0_sigma = 0.0;  ///< standard error [m/s]; NaN when not given
  double e = 0.0;
  double e_sigma = 0.0;  ///< standard error; NaN when not given
  ErrorModel e_error = ErrorModel::ratio;
  int line = 0;  ///< line in the file, for messages
};

/// Reads and validates a data file; throws InputError naming the file, line, column and value.
std::vector<Measurement> read_measurements(const std::string& path);

/// The required column names, in the documented order.
const std::vector<std::string>& measurement_columns();
/// The optional column names (the liquid bridge's data), in the documented order.
const std::vector<std::string>& optional_measurement_columns();

}  // namespace pendular::validation
