#include "app/option_checks.hpp"

#include <cerrno>
#include <cstdlib>
#include <string>

#include <cmath>

#include <fmt/format.h>

#include "src/errors.hpp"

namespace pendular::cli {

CLI::Validator seed_range() {
  return CLI::Validator(
      [](const std::string& text) -> std::string {
        const bool digits = !text.empty() && text.find_first_not_of("0123456789") == std::string::npos;
        errno = 0;
        if (digits) static_cast<void>(std::strtoull(text.c_str(), nullptr, 10));
        if (digits && errno != ERANGE) return "";
        return fmt::format("value \"{}\" is out of range; allowed: an integer 0 to 18446744073709551615", text);
      },
      "0 to 2^64 - 1");
}

std::string speed_source(bool from_St, double value, double v0) {
  return from_St ? fmt::format("--St = {} (v0 = {:.4g} m/s)", value, v0) : fmt::format("--v0 = {}", value);
}

double impact_speed_from(const Case& c, const std::optional<double>& St, const std::optional<double>& v0) {
  if (St.has_value() == v0.has_value()) throw InputError("give exactly one of --St and --v0");
  const double x = St ? *St : *v0;
  if (!std::isfinite(x) || x <= 0.0) {
    throw InputError(fmt::format("{} = {} is out of range; allowed: finite values > 0", St ? "--St" : "--v0", x));
  }
  const double speed = St ? impact_speed(c, *St) : *v0;
  validate_impact_speed(c, speed, speed_source(St.has_value(), x, speed));
  return speed;
}

}  // namespace pendular::cli
