#include "validation/measured_data.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <filesystem>
#include <map>
#include <utility>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "pendular/errors.hpp"
#include "src/io/csv.hpp"
#include "src/io/parse.hpp"
#include "src/presets.hpp"

namespace pendular::validation {

const std::vector<std::string>& measurement_columns() {
  static const std::vector<std::string> names = {
      "series",          "radius",    "density",        "youngs_modulus", "poisson_ratio",
      "restitution_dry", "viscosity", "film_thickness", "roughness",      "v0",
      "v0_sigma",        "e",         "e_sigma"};
  return names;
}

const std::vector<std::string>& optional_measurement_columns() {
  static const std::vector<std::string> names = {"surface_tension", "liquid_density", "contact_angle", "bridge_volume",
                                                 "e_error"};
  return names;
}

ErrorModel parse_error_model(const std::string& text, const std::string& field) {
  if (text == "ratio") return ErrorModel::ratio;
  if (text == "independent") return ErrorModel::independent;
  throw InputError(fmt::format("{} = \"{}\" is not allowed; allowed: ratio, independent", field, io::excerpt(text)));
}

std::string to_string(ErrorModel m) { return m == ErrorModel::ratio ? "ratio" : "independent"; }

namespace {

using ColumnIndex = std::map<std::string, std::size_t>;

/// The header line: every column once, the required ones present, no unknown ones.
ColumnIndex read_header(const std::vector<std::string>& cells, const std::string& path, int number) {
  ColumnIndex index;
  for (std::size_t i = 0; i < cells.size(); ++i) {
    if (!index.emplace(cells[i], i).second) {
      throw InputError(fmt::format("--data {}: column '{}' appears twice in the header (line {})", path,
                                   io::excerpt(cells[i]), number));
    }
  }
  for (const std::string& name : measurement_columns()) {
    if (!index.count(name)) {
      throw InputError(fmt::format("--data {}: column '{}' is missing from the header (line {}); required: {}", path,
                                   name, number, fmt::join(measurement_columns(), ", ")));
    }
  }
  const auto& required = measurement_columns();
  const auto& optional = optional_measurement_columns();
  for (const auto& [name, i] : index) {
    if (std::find(required.begin(), required.end(), name) == required.end() &&
        std::find(optional.begin(), optional.end(), name) == optional.end()) {
      throw InputError(
          fmt::format("--data {}: column '{}' (line {}) is not a known column; known: {}, and "
                      "optionally {}",
                      path, io::excerpt(name), number, fmt::join(required, ", "), fmt::join(optional, ", ")));
    }
  }
  return index;
}

/// One data line: the spheres and the film as a validated case, and the measured v0 and e.
Measurement read_row(const std::vector<std::string>& cells, const ColumnIndex& index, const std::string& path,
                     int number) {
  if (cells.size() > index.size()) {
    throw InputError(
        fmt::format("--data {} line {}: {} values for {} columns", path, number, cells.size(), index.size()));
  }
  auto cell = [&](const std::string& name) -> std::string {
    const auto it = index.find(name);
    return it != index.end() && it->second < cells.size() ? cells[it->second] : "";
  };
  auto number_of = [&](const std::string& name, bool optional) {
    const std::string text = cell(name);
    if (text.empty()) {
      if (optional) return std::nan("");
      throw InputError(fmt::format("--data {} line {}: {} is empty", path, number, name));
    }
    const auto x = io::parse_double(text);
    if (!x || std::isnan(*x)) {
      throw InputError(
          fmt::format("--data {} line {}: {} = \"{}\" is not a number", path, number, name, io::excerpt(text)));
    }
    return *x;
  };
  Measurement m;
  m.line = number;
  m.series = cell("series");
  if (m.series.empty()) throw InputError(fmt::format("--data {} line {}: series is empty", path, number));
  Case c = default_case();
  c.name = m.series;
  c.striker.radius = number_of("radius", false);
  c.striker.density = number_of("density", false);
  c.striker.youngs_modulus = number_of("youngs_modulus", false);
  c.striker.poisson_ratio = number_of("poisson_ratio", false);
  c.target = c.striker;
  c.restitution_dry = number_of("restitution_dry", false);
  c.liquid.viscosity = number_of("viscosity", false);
  c.liquid.film_thickness = number_of("film_thickness", false);
  c.model.roughness = number_of("roughness", false);
  auto optional_number = [&](const std::string& name, double& target) {
    if (const double x = number_of(name, true); !std::isnan(x)) target = x;
  };
  optional_number("surface_tension", c.liquid.surface_tension);
  optional_number("liquid_density", c.liquid.density);
  optional_number("contact_angle", c.model.effects.contact_angle);
  optional_number("bridge_volume", c.model.effects.bridge_volume);
  try {
    validate(c);
  } catch (const InputError& e) {
    throw InputError(fmt::format("--data {} line {}: {}", path, number, e.what()));
  }
  m.collision = c;
  m.v0 = number_of("v0", false);
  m.v0_sigma = number_of("v0_sigma", true);
  m.e = number_of("e", false);
  m.e_sigma = number_of("e_sigma", true);
  auto check = [&](bool ok, const char* name, double value, const char* range) {
    if (!ok)
      throw InputError(
          fmt::format("--data {} line {}: {} = {} is out of range; allowed: {}", path, number, name, value, range));
  };
  check(std::isfinite(m.v0) && m.v0 > 0.0, "v0", m.v0, "v0 > 0 m/s");
  validate_impact_speed(m.collision, m.v0, fmt::format("--data {} line {}: v0 = {}", path, number, m.v0));
  check(cell("v0_sigma").empty() || (std::isfinite(m.v0_sigma) && m.v0_sigma > 0.0), "v0_sigma", m.v0_sigma,
        "empty or > 0 m/s");
  // tracking noise puts a stick's e a little below 0 (`track` does not clip it) and a lively
  // rebound's a little above 1; e_sigma must cover it
  check(std::isfinite(m.e) && m.e >= -0.5 && m.e <= 1.5, "e", m.e, "-0.5 <= e <= 1.5 (outside 0..1 by noise only)");
  if (const std::string model = cell("e_error"); !model.empty()) {
    m.e_error = parse_error_model(model, fmt::format("--data {} line {}: e_error", path, number));
  }
  check(cell("e_sigma").empty() || (std::isfinite(m.e_sigma) && m.e_sigma > 0.0), "e_sigma", m.e_sigma, "empty or > 0");
  return m;
}

/// The columns that describe a series' spheres and film (everything but the collision's own v0, e
/// and their errors): one series name, one pair of spheres.
std::vector<std::pair<const char*, double>> series_description(const Case& c) {
  return {{"radius", c.striker.radius},
          {"density", c.striker.density},
          {"youngs_modulus", c.striker.youngs_modulus},
          {"poisson_ratio", c.striker.poisson_ratio},
          {"restitution_dry", c.restitution_dry},
          {"viscosity", c.liquid.viscosity},
          {"film_thickness", c.liquid.film_thickness},
          {"roughness", c.model.roughness},
          {"surface_tension", c.liquid.surface_tension},
          {"liquid_density", c.liquid.density},
          {"contact_angle", c.model.effects.contact_angle},
          {"bridge_volume", c.model.effects.bridge_volume}};
}

/// Refuses a series name given to rows that describe different spheres or films: the analyses
/// fit per series, and would merge them.
void check_series_are_one_pair(const std::vector<Measurement>& rows, const std::string& path) {
  std::map<std::string, const Measurement*> first;
  for (const Measurement& m : rows) {
    const auto [it, added] = first.emplace(m.series, &m);
    if (added) continue;
    const auto a = series_description(it->second->collision), b = series_description(m.collision);
    for (std::size_t k = 0; k < a.size(); ++k) {
      if (a[k].second == b[k].second) continue;
      throw InputError(fmt::format(
          "--data {}: series '{}' describes two different pairs: {} = {} on line {} but {} on line {}; a series is "
          "one pair of spheres and one film, so give each its own series name",
          path, io::excerpt(m.series), a[k].first, a[k].second, it->second->line, b[k].second, m.line));
    }
  }
}

}  // namespace

std::vector<Measurement> read_measurements(const std::string& path) {
  if (std::filesystem::is_directory(path)) throw InputError(fmt::format("--data {}: is a directory, not a file", path));
  std::ifstream in(path);
  if (!in) throw InputError(fmt::format("--data {}: cannot read the file", path));
  io::CsvReader reader(in, "--data " + path);
  ColumnIndex index;
  std::vector<Measurement> rows;
  while (const auto record = reader.next()) {
    if (index.empty()) {
      index = read_header(record->fields, path, record->line);
    } else {
      rows.push_back(read_row(record->fields, index, path, record->line));
    }
  }
  if (index.empty()) throw InputError(fmt::format("--data {}: no header line", path));
  if (rows.empty()) throw InputError(fmt::format("--data {}: no data rows", path));
  check_series_are_one_pair(rows, path);
  return rows;
}

}  // namespace pendular::validation
