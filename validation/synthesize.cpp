#include "validation/synthesize.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <optional>
#include <random>

#include <fmt/format.h>
#include <toml++/toml.h>

#include "reference/reference_solver.hpp"
#include "src/case_io.hpp"
#include "pendular/errors.hpp"
#include "src/io/atomic_file.hpp"
#include "src/io/csv.hpp"
#include "src/io/metadata.hpp"
#include "src/presets.hpp"
#include "src/toml_text.hpp"

namespace pendular::validation {

namespace {

double number(const toml::node* node, const std::string& field, double fallback) {
  if (!node) return fallback;
  if (auto v = node->value<double>()) return *v;
  throw InputError(fmt::format("design: {} = {} is not a number", field, toml_text(*node)));
}

void require(bool ok, const char* field, double value, const char* range) {
  if (!ok) throw InputError(fmt::format("design: {} = {} is out of range; allowed: {}", field, value, range));
}

toml::table parse_design_file(const std::string& path) {
  toml::table file = read_toml_file(path, "design");
  for (const auto& [key, node] : file) {
    const std::string k(key.str());
    if (k != "seed" && k != "noise" && k != "truth" && k != "series") {
      throw InputError(fmt::format("design {}: {} is not a known key; allowed: seed, noise, truth, series", path, k));
    }
  }
  return file;
}

std::uint64_t read_seed(const toml::table& file) {
  const double seed = number(file.get("seed"), "seed", 1.0);
  if (!(seed >= 0.0 && seed < 1.8e19 && seed == std::floor(seed))) {
    throw InputError(fmt::format("design: seed = {} is out of range; allowed: integers >= 0", seed));
  }
  return static_cast<std::uint64_t>(seed);
}

NoiseDesign read_noise(const toml::table& file) {
  NoiseDesign n;
  if (const toml::table* t = file["noise"].as_table()) {
    for (const auto& [key, node] : *t) {
      const std::string k(key.str());
      if (k == "fps")
        n.fps = number(&node, "noise.fps", 0.0);
      else if (k == "sigma_x")
        n.sigma_x = number(&node, "noise.sigma_x", 0.0);
      else if (k == "window")
        n.window = static_cast<int>(number(&node, "noise.window", 0.0));
      else if (k == "viscosity_offset")
        n.viscosity_offset = number(&node, "noise.viscosity_offset", 0.0);
      else if (k == "film_offset")
        n.film_offset = number(&node, "noise.film_offset", 0.0);
      else if (k == "e_error") {
        const std::optional<std::string> text = node.value<std::string>();
        if (!text) throw InputError("design: noise.e_error must be a string: \"ratio\" or \"independent\"");
        n.e_error = parse_error_model(*text, "design: noise.e_error");
      } else if (k == "e_sigma")
        n.e_sigma = number(&node, "noise.e_sigma", 0.0);
      else {
        throw InputError(
            fmt::format("design: noise.{} is not a known key; allowed: fps, sigma_x, window, "
                        "viscosity_offset, film_offset, e_error, e_sigma",
                        k));
      }
    }
  }
  require(std::isfinite(n.fps) && n.fps > 0.0, "noise.fps", n.fps, "> 0 frames/s");
  require(std::isfinite(n.sigma_x) && n.sigma_x >= 0.0, "noise.sigma_x", n.sigma_x, ">= 0 m");
  require(n.window >= 5, "noise.window", n.window, ">= 5 frames");
  require(n.viscosity_offset >= 0.0 && n.viscosity_offset < 0.3, "noise.viscosity_offset", n.viscosity_offset,
          "0 <= offset < 0.3 (relative)");
  require(n.film_offset >= 0.0 && n.film_offset < 0.3, "noise.film_offset", n.film_offset, "0 <= offset < 0.3");
  require(std::isfinite(n.e_sigma) && n.e_sigma > 0.0 && n.e_sigma < 0.5, "noise.e_sigma", n.e_sigma,
          "0 < e_sigma < 0.5");
  return n;
}

/// The truth model, as --set overrides of each series' case; its capillary bridge, where one is
/// switched on, takes the fuller Rabinovich form unless the design names the form (the fit's is
/// Willett's: the data are not the fit's own model).
std::vector<std::string> read_truth(const toml::table& file) {
  std::vector<std::string> truth = {"model.effects.capillary_form=\"rabinovich\""};
  if (const toml::table* t = file["truth"].as_table()) {
    for (const auto& [key, node] : *t) {
      const std::string k(key.str());
      if (const toml::table* effects = node.as_table(); effects && k == "effects") {
        for (const auto& [id, value] : *effects) {
          truth.push_back(fmt::format("model.effects.{}={}", std::string(id.str()), toml_text(value)));
        }
      } else {
        truth.push_back(fmt::format("model.{}={}", k, toml_text(node)));
      }
    }
  }
  return truth;
}

/// One [[series]]: its case is the preset under the design's truth, then the series' own
/// overrides, then the command line's.
SeriesDesign read_series(const toml::node& node, const std::vector<std::string>& truth,
                         const std::vector<std::string>& sets) {
  const toml::table* s = node.as_table();
  if (!s) throw InputError("design: each [[series]] must be a table");
  SeriesDesign sd;
  const auto name = (*s)["name"].value<std::string>();
  if (!name || name->empty()) throw InputError("design: a [[series]] has no name");
  sd.name = *name;
  std::optional<std::string> preset_name = (*s)["preset"].value<std::string>();
  std::vector<std::string> case_sets;
  if (const toml::array* extra = (*s)["set"].as_array()) {
    for (const toml::node& e : *extra) {
      if (auto text = e.value<std::string>())
        case_sets.push_back(*text);
      else
        throw InputError(fmt::format("design: series {}: set entries must be strings table.key=value", sd.name));
    }
  }
  case_sets.insert(case_sets.begin(), truth.begin(), truth.end());
  case_sets.insert(case_sets.end(), sets.begin(), sets.end());
  sd.collision = load_case({std::nullopt, preset_name, case_sets});
  const toml::array* v0 = (*s)["v0"].as_array();
  if (!v0 || v0->size() != 2) {
    throw InputError(fmt::format("design: series {}: v0 must be [lowest, highest] in m/s", sd.name));
  }
  sd.v0_min = number(v0->get(0), "v0", 0.0);
  sd.v0_max = number(v0->get(1), "v0", 0.0);
  require(std::isfinite(sd.v0_min) && sd.v0_min > 0.0 && sd.v0_max >= sd.v0_min && sd.v0_max < 100.0, "v0[0]",
          sd.v0_min, "0 < lowest <= highest < 100 m/s");
  validate_impact_speed(sd.collision, sd.v0_max, fmt::format("design: series {}: v0[1] = {}", sd.name, sd.v0_max));
  validate_impact_speed(sd.collision, sd.v0_min, fmt::format("design: series {}: v0[0] = {}", sd.name, sd.v0_min));
  sd.points = static_cast<int>(number((*s).get("points"), "points", 10.0));
  require(sd.points >= 1 && sd.points <= 10000, "points", sd.points, "1..10000");
  for (const auto& [key, unused] : *s) {
    const std::string k(key.str());
    if (k != "name" && k != "preset" && k != "set" && k != "v0" && k != "points") {
      throw InputError(
          fmt::format("design: series {}: {} is not a known key; allowed: name, preset, set, v0, "
                      "points",
                      sd.name, k));
    }
  }
  return sd;
}

}  // namespace

Design read_design(const std::string& path, const std::vector<std::string>& sets) {
  const toml::table file = parse_design_file(path);
  Design d;
  d.source = path;
  d.seed = read_seed(file);
  d.noise = read_noise(file);
  const std::vector<std::string> truth = read_truth(file);
  const toml::array* series = file["series"].as_array();
  if (!series || series->empty()) throw InputError("design: no [[series]]; give at least one");
  for (const toml::node& node : *series) d.series.push_back(read_series(node, truth, sets));
  return d;
}

double speed_sigma(const NoiseDesign& noise) {
  const double dt = 1.0 / noise.fps;
  return std::sqrt(2.0) * noise.sigma_x * std::sqrt(40.0) / (8.0 * dt * noise.window);
}

std::vector<Measurement> synthesize(const Design& design,
                                    const std::function<void(std::size_t, std::size_t)>& progress) {
  std::size_t total = 0;
  for (const SeriesDesign& s : design.series) total += static_cast<std::size_t>(s.points);
  std::mt19937_64 rng(design.seed);
  std::normal_distribution<double> gauss(0.0, 1.0);
  const double sigma = speed_sigma(design.noise);
  std::vector<Measurement> rows;
  for (const SeriesDesign& s : design.series) {
    Case truth = s.collision;
    truth.solver.rtol = 1e-12;  // tighter than any fit of these data uses
    truth.liquid.viscosity *= std::max(0.5, 1.0 + design.noise.viscosity_offset * gauss(rng));
    truth.liquid.film_thickness *= std::max(0.5, 1.0 + design.noise.film_offset * gauss(rng));
    validate(truth);
    // the file reports the series' nominal case, with the default model switches a reader assumes
    Case reported = default_case();
    reported.striker = s.collision.striker;
    reported.target = s.collision.target;
    reported.restitution_dry = s.collision.restitution_dry;
    reported.liquid = s.collision.liquid;
    reported.model.roughness = s.collision.model.roughness;
    reported.model.effects.contact_angle = s.collision.model.effects.contact_angle;
    reported.model.effects.bridge_volume = s.collision.model.effects.bridge_volume;
    for (int i = 0; i < s.points; ++i) {
      const double f = s.points > 1 ? static_cast<double>(i) / (s.points - 1) : 0.0;
      const double v0 = s.v0_min * std::pow(s.v0_max / s.v0_min, f);
      const Outcome o = solve_reference(truth, v0);
      Measurement m;
      m.series = s.name;
      m.collision = reported;
      m.v0 = std::max(1e-6, v0 + sigma * gauss(rng));
      m.v0_sigma = sigma;
      m.e_error = design.noise.e_error;
      if (m.e_error == ErrorModel::ratio) {
        const double vf = o.e * v0 + sigma * gauss(rng);
        m.e = std::clamp(vf / m.v0, 0.0, 1.0);
        m.e_sigma = sigma * std::sqrt(1.0 + m.e * m.e) / m.v0;
      } else {
        const double noise = design.noise.e_sigma * gauss(rng);  // drawn for every row: one stream per seed
        m.e = o.e > 0.0 ? std::min(o.e + noise, 1.0) : 0.0;
        m.e_sigma = design.noise.e_sigma;
      }
      rows.push_back(m);
      if (progress) progress(rows.size(), total);
    }
  }
  return rows;
}

void write_measurements(const std::string& path, const std::vector<Measurement>& rows, const Design& design) {
  io::AtomicFile file(path);
  {
    std::ofstream out(file.temp());
    if (!out) throw InputError("--out " + path + ": cannot write");
    nlohmann::json meta = io::build_metadata();
    meta["command"] = "pendular synthesize";
    meta["design"] = design.source;
    meta["seed"] = design.seed;
    meta["noise"] = {{"fps", design.noise.fps},
                     {"sigma_x", design.noise.sigma_x},
                     {"window", design.noise.window},
                     {"speed_sigma", speed_sigma(design.noise)},
                     {"viscosity_offset", design.noise.viscosity_offset},
                     {"film_offset", design.noise.film_offset},
                     {"e_error", to_string(design.noise.e_error)},
                     {"e_sigma", design.noise.e_sigma}};
    out << "# Synthetic collisions (pendular synthesize): the reference solver at rtol 1e-12 under the truth\n"
           "# model below, with tracking noise on v0 and the rebound speed and hidden per-series offsets in\n"
           "# viscosity and film thickness (the columns give the nominal values). SI units.\n";
    out << "# metadata: " << meta.dump() << '\n';
    for (const SeriesDesign& s : design.series)
      out << "# truth " << io::one_line(s.name) << ": " << to_json(s.collision)["model"].dump() << '\n';
    bool first = true;
    for (const auto* names : {&measurement_columns(), &optional_measurement_columns()}) {
      for (const std::string& c : *names) {
        out << (first ? "" : ",") << c;
        first = false;
      }
    }
    out << '\n';
    for (const Measurement& m : rows) {
      const Case& c = m.collision;
      out << io::csv_field(m.series)
          << fmt::format(
                 ",{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g}",
                 c.striker.radius, c.striker.density, c.striker.youngs_modulus, c.striker.poisson_ratio,
                 c.restitution_dry, c.liquid.viscosity, c.liquid.film_thickness, c.model.roughness, m.v0, m.v0_sigma,
                 m.e, m.e_sigma)
          << fmt::format(",{:.17g},{:.17g},{:.17g},{:.17g},{}\n", c.liquid.surface_tension, c.liquid.density,
                         c.model.effects.contact_angle, c.model.effects.bridge_volume, to_string(m.e_error));
    }
    if (!out) throw InputError("--out " + path + ": writing failed");
  }
  file.commit();
}

}  // namespace pendular::validation
