#pragma once
/// Checks of command-line values that CLI11's conversions would let through silently.
#include <CLI/CLI.hpp>

namespace pendular::cli {

/// A random seed: the decimal digits of an integer 0 to 2^64 - 1 (CLI11 alone turns "-1" into
/// 2^64 - 1).
CLI::Validator seed_range();

}  // namespace pendular::cli
