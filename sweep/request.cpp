#include "sweep/request.hpp"

#include <cmath>
#include <utility>

#include <fmt/format.h>

#include "pendular/errors.hpp"

namespace pendular {

Case apply_dem_options(Case c, const DemOptions& options, SolverKind solver) {
  if (solver != SolverKind::dem) {  // an option that would do nothing is refused, not ignored
    for (const auto& [name, given] :
         {std::pair{"--dt", options.dt.has_value()}, std::pair{"--stride", options.stride.has_value()},
          std::pair{"--readout", options.readout.has_value()}, std::pair{"--scheme", options.scheme.has_value()}}) {
      if (given) {
        throw InputError(
            fmt::format("{} applies to --solver dem only; the solver here is {}", name, to_string(solver)));
      }
    }
  }
  DemSettings& d = c.solver.dem;
  if (options.dt) d.dt = *options.dt;
  if (options.stride) d.stride = *options.stride;
  if (options.readout) d.readout = parse_choice(dem_readouts, "--readout", *options.readout);
  if (options.scheme) d.scheme = parse_choice(dem_schemes, "--scheme", *options.scheme);
  if (c.model.time_limit) d.t_end = *c.model.time_limit;
  validate(c);
  return c;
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

std::vector<double> impact_speeds(const Case& c, std::vector<double> values, bool from_St) {
  for (double& s : values) {
    const double given = s;
    if (!std::isfinite(given) || given <= 0.0) {
      throw InputError(
          fmt::format("{} = {} is out of range; allowed: finite values > 0", from_St ? "--St" : "--v0", given));
    }
    if (from_St) s = impact_speed(c, s);
    validate_impact_speed(c, s, speed_source(from_St, given, s));
  }
  return values;
}

void check_dem_step(const Case& c, SolverKind solver, double fastest_v0) {
  if (solver != SolverKind::dem || c.model.contact == ContactLaw::instantaneous) return;
  const double t_c = hertz_contact_time(c, fastest_v0), dt = c.solver.dem.dt;
  if (dt > 0.1 * t_c) {
    throw InputError(fmt::format(
        "--dt = {} s resolves the Hertz contact (t_c = {:.3g} s at v0 = {:.4g} m/s) in {:.3g} steps; allowed: dt <= "
        "t_c / 10 = {:.3g} s",
        dt, t_c, fastest_v0, t_c / dt, 0.1 * t_c));
  }
}

void check_critical_tolerance(double rel_tol) {
  if (!(rel_tol >= 1e-15 && rel_tol <= 1e-2)) {
    throw InputError(fmt::format("--rel-tol = {} is out of range; allowed: 1e-15 <= rel-tol <= 1e-2", rel_tol));
  }
}

}  // namespace pendular
