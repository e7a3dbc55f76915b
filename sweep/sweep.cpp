#include "sweep/sweep.hpp"

#include <cmath>
#include <sstream>

#include <fmt/format.h>

#include "src/case_io.hpp"
#include "pendular/errors.hpp"
#include "src/resources.hpp"
#include "src/io/metadata.hpp"
#include "src/io/parse.hpp"

namespace pendular {
namespace {

double parse_number(const std::string& text, const std::string& option, const std::string& spec) {
  const auto parsed = io::parse_double(text);
  if (!parsed) {
    throw InputError(
        fmt::format("{} = \"{}\" is malformed: \"{}\" is not a number; allowed: "
                    "start:stop:count or a comma list of numbers > 0",
                    option, spec, text));
  }
  const double x = *parsed;
  if (!std::isfinite(x) || x <= 0.0) {
    throw InputError(fmt::format("{} = \"{}\": value {} is out of range; allowed: finite values > 0", option, spec, x));
  }
  return x;
}

}  // namespace

std::vector<double> parse_values(const std::string& spec, bool log, const std::string& option) {
  std::vector<std::string> parts;
  const char sep = spec.find(':') != std::string::npos ? ':' : ',';
  std::stringstream ss(spec);
  for (std::string p; std::getline(ss, p, sep);) parts.push_back(p);
  if (spec.empty() || parts.empty()) throw InputError(fmt::format("{} is empty", option));
  if (sep == ',') {
    std::vector<double> values;
    for (const auto& p : parts) values.push_back(parse_number(p, option, spec));
    return values;
  }
  if (parts.size() != 3) {
    throw InputError(fmt::format("{} = \"{}\" is malformed; allowed: start:stop:count", option, spec));
  }
  const double start = parse_number(parts[0], option, spec);
  const double stop = parse_number(parts[1], option, spec);
  const double count = parse_number(parts[2], option, spec);
  if (count < 2 || count > 1e7 || count != std::floor(count)) {
    throw InputError(
        fmt::format("{} = \"{}\": count = {} is out of range; allowed: an integer "
                    "2 <= count <= 1e7",
                    option, spec, parts[2]));
  }
  if (stop <= start) {
    throw InputError(fmt::format("{} = \"{}\": stop = {} must exceed start = {}", option, spec, stop, start));
  }
  const auto n = static_cast<std::size_t>(count);
  std::vector<double> values(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double f = static_cast<double>(i) / static_cast<double>(n - 1);
    values[i] = log ? start * std::pow(stop / start, f) : start + (stop - start) * f;
  }
  values.back() = stop;
  return values;
}

double sweep_memory_estimate(std::size_t points) {
  constexpr double events_per_solve = 12.0, columns = 40.0, text_per_row = 64.0;
  const double per_row = static_cast<double>(sizeof(Outcome)) + events_per_solve * sizeof(EventRecord) +
                         columns * sizeof(double) + text_per_row;
  return static_cast<double>(points) * per_row;
}

void check_sweep_fits(std::size_t points, const std::string& option) {
  const double need = sweep_memory_estimate(points), limit = 0.5 * usable_memory();
  if (need > limit) {
    throw InputError(fmt::format(
        "{}: {} points need about {:.3g} GB (the outcomes and the table are held until the file is written), above "
        "half of the {:.3g} GB this process may use; allowed: at most {:.0f} points here (split the table)",
        option, points, need / 1e9, 2.0 * limit / 1e9, std::floor(static_cast<double>(points) * limit / need)));
  }
}

std::vector<Outcome> sweep(const Case& c, const std::vector<double>& speeds, SolverKind solver,
                           const Progress& progress) {
  std::vector<Outcome> rows;
  rows.reserve(speeds.size());
  for (double v0 : speeds) {
    rows.push_back(solve(c, v0, solver));
    if (progress) progress(rows.size(), speeds.size());
  }
  return rows;
}

io::Table outcome_table(const Case& c, const std::vector<Outcome>& rows, SolverKind solver) {
  auto numeric = [&](std::string name, std::string unit, std::string description, auto get) {
    std::vector<double> v;
    for (const Outcome& o : rows) v.push_back(static_cast<double>(get(o)));
    return io::Column{std::move(name), std::move(unit), std::move(description), v};
  };
  std::vector<std::string> labels;
  for (const Outcome& o : rows) labels.push_back(outcome_label(o));
  io::Table t;
  t.columns = {
      numeric("St", "-", "Stokes number m* v0 / (6 pi mu r*^2), seed Eq. 2", [](const Outcome& o) { return o.St; }),
      numeric("v0", "m/s", "impact speed", [](const Outcome& o) { return o.v0; }),
      numeric("e", "-", "wet restitution: separation speed at h = h0 over v0 (0 if agglomerated)",
              [](const Outcome& o) { return o.e; }),
      io::Column{"outcome", "-", "rebound or agglomerated", labels},
      numeric("Ca", "-", "capillary number 3 mu v0 r* / (sigma h0), seed Eq. 1", [](const Outcome& o) { return o.Ca; }),
      numeric("v_striker_final", "m/s", "velocity of the striker at the end",
              [](const Outcome& o) { return o.v_striker_final; }),
      numeric("v_target_final", "m/s", "velocity of the target at the end",
              [](const Outcome& o) { return o.v_target_final; }),
      numeric("contact_duration", "s", "duration of solid contact (NaN: not computed)",
              [](const Outcome& o) { return o.contact_duration; }),
      numeric("max_overlap", "m", "maximum overlap in solid contact (NaN: not computed)",
              [](const Outcome& o) { return o.max_overlap; }),
      numeric("closest_gap", "m", "closest gap while the film acted, before solid contact",
              [](const Outcome& o) { return o.closest_gap; }),
      numeric("t_final", "s", "time of the last event after film contact (NaN: not computed)",
              [](const Outcome& o) { return o.t_final; }),
      numeric("signed_outcome", "-", "e if rebound, else minus the missing distance to h0 over h0",
              [](const Outcome& o) { return o.signed_outcome; }),
      numeric("energy_residual", "-", "(KE lost - viscous work - contact work) / KE0",
              [](const Outcome& o) { return o.energy.relative_residual(); }),
      numeric("steps", "-", "CVODE steps", [](const Outcome& o) { return o.stats.steps; }),
      numeric("rhs_evals", "-", "CVODE right-hand-side evaluations",
              [](const Outcome& o) { return o.stats.rhs_evals; }),
      numeric("root_evals", "-", "CVODE root-function evaluations",
              [](const Outcome& o) { return o.stats.root_evals; }),
      numeric("error_test_failures", "-", "CVODE error-test failures",
              [](const Outcome& o) { return o.stats.error_test_failures; }),
  };
  SolverStats total;
  for (const Outcome& o : rows) {
    total.steps += o.stats.steps;
    total.rhs_evals += o.stats.rhs_evals;
    total.root_evals += o.stats.root_evals;
    total.error_test_failures += o.stats.error_test_failures;
  }
  t.metadata = io::build_metadata();
  t.metadata["case_name"] = c.name;
  t.metadata["case"] = to_json(c);
  t.metadata["solver"] = std::string(to_string(solver));
  t.metadata["rtol"] = c.solver.rtol;
  t.metadata["arrest_fraction"] = arrest_threshold(c.solver.rtol);
  t.metadata["contact"] = std::string(to_string(c.model.contact));
  t.metadata["damping"] = std::string(to_string(c.model.damping));
  t.metadata["lubrication"] = std::string(to_string(c.model.lubrication));
  t.metadata["min_separation"] = std::string(to_string(c.model.min_separation));
  t.metadata["units"] = "SI";
  t.metadata["total_steps"] = total.steps;
  t.metadata["total_rhs_evals"] = total.rhs_evals;
  t.metadata["total_root_evals"] = total.root_evals;
  t.metadata["total_error_test_failures"] = total.error_test_failures;
  return t;
}

}  // namespace pendular
