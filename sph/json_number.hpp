#pragma once
/// A number for a summary, or null where it is NaN (not measured, not reached): JSON has no NaN.
#include <cmath>

#include <nlohmann/json.hpp>

namespace pendular::sph {

inline nlohmann::json number_or_null(double x) { return std::isnan(x) ? nlohmann::json() : nlohmann::json(x); }

}  // namespace pendular::sph
