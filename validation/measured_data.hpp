#pragma once
/// Measured collisions in long-form CSV (issue 5): one row per collision, SI units, with the
/// header names exactly
///   series, radius, density, youngs_modulus, poisson_ratio, restitution_dry, viscosity,
///   film_thickness, roughness, v0, v0_sigma, e, e_sigma
/// (any order; `#` lines are comments; the two sigma columns are standard errors and may be
/// empty). Every row carries its whole case, so series with different spheres and films mix.
#include <string>
#include <vector>

#include "src/case.hpp"

namespace pendular::validation {

struct Measurement {
  std::string series;
  Case collision;          ///< both spheres from the row; model switches from the default case
  double v0 = 0.0;         ///< [m/s]
  double v0_sigma = 0.0;   ///< standard error [m/s]; NaN when not given
  double e = 0.0;
  double e_sigma = 0.0;    ///< standard error; NaN when not given
  int line = 0;            ///< line in the file, for messages
};

/// Reads and validates a data file; throws InputError naming the file, line, column and value.
std::vector<Measurement> read_measurements(const std::string& path);

/// The column names, in the documented order.
const std::vector<std::string>& measurement_columns();

}  // namespace pendular::validation
