#pragma once
/// Checks of command-line values that CLI11's conversions would let through silently.
#include <optional>
#include <string>

#include <CLI/CLI.hpp>

#include "src/case.hpp"

namespace pendular::cli {

/// A random seed: the decimal digits of an integer 0 to 2^64 - 1 (CLI11 alone turns "-1" into
/// 2^64 - 1).
CLI::Validator seed_range();

/// The input that gave an impact speed, for messages: "--v0 = 3" or "--St = 5 (v0 = 0.3 m/s)".
std::string speed_source(bool from_St, double value, double v0);

/// Exactly one of --St / --v0, finite and > 0, giving an impact speed the model holds for
/// (validate_impact_speed); InputError otherwise.
double impact_speed_from(const Case& c, const std::optional<double>& St, const std::optional<double>& v0);

}  // namespace pendular::cli
