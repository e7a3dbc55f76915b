#include "validation/discrepancy_model.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <numbers>
#include <stdexcept>
#include <utility>
#include <sstream>

#include <fmt/format.h>
#include <gsl/gsl_cdf.h>
#include <gsl/gsl_integration.h>
#include <gsl/gsl_randist.h>

#include "reference/closed_form.hpp"
#include "reference/reference_solver.hpp"
#include "src/capabilities.hpp"
#include "src/effects.hpp"
#include "pendular/errors.hpp"
#include "src/kernels/effects.hpp"

namespace pendular::validation {

Baseline parse_baseline(const std::string& name) {
  if (name == "glass-transition") return Baseline::glass_transition;
  if (name == "constant") return Baseline::constant;
  throw InputError("--baseline = \"" + name + "\" is not allowed; allowed: glass-transition, constant");
}

std::string to_string(Baseline b) { return b == Baseline::glass_transition ? "glass-transition" : "constant"; }

const std::vector<Candidate>& catalogue() {
  static const std::vector<Candidate> list = [] {
    std::vector<Candidate> rows;
    for (const EffectSpec& spec : effect_specs) {
      const CandidateSpec& c = spec.candidate;
      if (!c.listed) continue;
      rows.push_back({std::string(spec.id), std::string(c.strength), std::string(c.unit), c.plausible_lo,
                      c.plausible_hi, c.scan_lo, c.scan_hi, std::string(c.signature), &spec});
    }
    return rows;
  }();
  return list;
}

const Candidate& find_candidate(const std::string& id) {
  for (const Candidate& c : catalogue()) {
    if (c.id == id) return c;
  }
  std::string allowed;
  for (const Candidate& c : catalogue()) allowed += (allowed.empty() ? "" : ", ") + c.id;
  throw InputError(fmt::format("--effects: \"{}\" is not a known effect id; allowed: {}", id, allowed));
}

std::vector<const Candidate*> parse_candidates(const std::string& list) {
  std::vector<const Candidate*> out;
  if (list.find_first_not_of(" ,") == std::string::npos) {
    throw InputError(
        fmt::format("--effects = \"{}\" names no effect; allowed: all, or candidate ids, comma-separated", list));
  }
  if (list == "all") {
    for (const Candidate& c : catalogue()) out.push_back(&c);
    return out;
  }
  std::stringstream ss(list);
  for (std::string id; std::getline(ss, id, ',');) {
    id.erase(0, id.find_first_not_of(' '));
    id.erase(id.find_last_not_of(' ') + 1);
    const Candidate* c = &find_candidate(id);
    if (std::find(out.begin(), out.end(), c) != out.end()) {
      throw InputError(fmt::format("--effects: \"{}\" is listed twice", id));
    }
    out.push_back(c);
  }
  if (out.empty()) throw InputError("--effects is empty; give ids separated by commas, or all");
  return out;
}

DataSet make_data_set(std::vector<Measurement> points) {
  DataSet d;
  d.points = std::move(points);
  std::map<std::string, std::size_t> index;
  for (const Measurement& m : d.points) {
    if (index.emplace(m.series, d.series.size()).second) d.series.push_back(m.series);
    d.series_of.push_back(index.at(m.series));
    d.classes.push_back(m.collision.model.roughness);
  }
  std::sort(d.classes.begin(), d.classes.end());
  d.classes.erase(std::unique(d.classes.begin(), d.classes.end()), d.classes.end());
  for (const Measurement& m : d.points) {
    const auto it = std::lower_bound(d.classes.begin(), d.classes.end(), m.collision.model.roughness);
    d.class_of.push_back(static_cast<std::size_t>(it - d.classes.begin()));
  }
  return d;
}

SeriesSpan series_span(const DataSet& data, std::size_t series) {
  SeriesSpan span;
  for (std::size_t i = 0; i < data.points.size(); ++i) {
    if (data.series_of[i] != series) continue;
    const Measurement& m = data.points[i];
    if (span.count++ == 0) {
      span.first = i;
      span.v0_min = span.v0_max = m.v0;
      span.e_min = span.e_max = m.e;
    }
    span.v0_min = std::min(span.v0_min, m.v0);
    span.v0_max = std::max(span.v0_max, m.v0);
    span.e_min = std::min(span.e_min, m.e);
    span.e_max = std::max(span.e_max, m.e);
  }
  return span;
}

std::string ModelSpec::name() const {
  std::string text = to_string(baseline);
  for (const Candidate* c : effects) text += " + " + c->id;
  return text;
}

std::string ModelSpec::parameter_name(std::size_t k, const DataSet& data) const {
  if (k < baseline_count()) {
    if (baseline == Baseline::glass_transition) return "ln P_gt";
    return fmt::format("ln h_min (Ra = {:g} m)", data.classes.at(k));
  }
  if (k < global_count()) return "ln " + effects.at(k - baseline_count())->strength;
  const std::size_t s = (k - global_count()) / 2;
  return fmt::format("{} offset, {}", (k - global_count()) % 2 == 0 ? "ln mu" : "ln h0", data.series.at(s));
}

ModelSpec baseline_spec(Baseline b, const DataSet& data) {
  ModelSpec s;
  s.baseline = b;
  s.class_count = data.classes.size();
  s.series_count = data.series.size();
  return s;
}

ModelSpec with_effect(ModelSpec spec, const Candidate& c) {
  spec.effects.push_back(&c);
  return spec;
}

namespace {

constexpr double beyond_scan_factor = 3.0;
constexpr double settle_time = 0.05;  ///< [s] after film contact, for the approach and contact
constexpr long step_budget = 400000;  ///< CVODE steps per phase; a collision takes < 2000

/// Puts strength x of candidate c into the case of row m, held within the row's allowed range
/// (a roughness factor scales the row's own roughness, kept below 0.95 h0).
void apply_effect(Case& c, const Candidate& candidate, double x, const Measurement& m) {
  const EffectSpec& spec = *candidate.spec;
  double& value = c.model.effects.*spec.value;
  if (spec.candidate.scales_roughness) {
    value = std::min(x * m.collision.model.roughness, 0.95 * c.liquid.film_thickness);
  } else {
    value = std::min(x, spec.upper);
  }
}

}  // namespace

Case point_case(const DataSet& data, std::size_t i, const ModelSpec& spec, const std::vector<double>& theta) {
  const Measurement& m = data.points.at(i);
  Case c = m.collision;
  c.solver.rtol = spec.rtol;
  const std::size_t s = data.series_of.at(i);
  c.liquid.viscosity *= std::exp(theta.at(spec.viscosity_index(s)));
  c.liquid.film_thickness *= std::exp(theta.at(spec.film_index(s)));
  if (spec.baseline == Baseline::glass_transition) {
    c.model.min_separation = MinSeparation::glass_transition;
    c.model.glass_transition_pressure = std::exp(theta.at(0));
  } else {
    c.model.min_separation = MinSeparation::constant;
    c.model.roughness = std::min(std::exp(theta.at(data.class_of.at(i))), 0.95 * c.liquid.film_thickness);
  }
  bool closed_form = true;
  for (std::size_t j = 0; j < spec.effects.size(); ++j) {
    const Candidate& effect = *spec.effects[j];
    // a fit may not wander past three times the scanned range (where the solver meets
    // pathological extremes, e.g. a film with no tension at all); there the strength is flat
    const double x = std::min(std::exp(theta.at(spec.strength_index(j))), beyond_scan_factor * effect.scan_hi);
    apply_effect(c, effect, x, m);
    closed_form = closed_form && effect.spec->in_closed_form();
  }
  if (!closed_form) {
    // Near St_c a pair can creep through the last of the film (where the Davis factor
    // vanishes), or through a stretched bridge, for seconds of model time and millions of
    // steps. It is given the time to settle and to cross the film (or stretch the bridge to
    // rupture) at readable_restitution v0; one still inside then would leave with e < readable_restitution, which
    // restitution() reads as 0 for every model alike. (The closed form needs no limit: it is
    // exact, with no time to run out.)
    const Effects& fx = c.model.effects;
    const double reach = fx.bridge() ? kernels::rupture_distance(
                                           fx.contact_angle, kernels::bridge_volume(fx.bridge_volume, reduced_radius(c),
                                                                                    c.liquid.film_thickness))
                                     : c.liquid.film_thickness;
    c.model.time_limit = settle_time + reach / (readable_restitution * m.v0);
    // a solve that chatters in some corner of a scan fails fast instead of after 1e6 steps
    c.solver.max_steps = step_budget;
  }
  return c;
}

double camera_reading(double e) {
  // 0 below readable_restitution, a linear ramp to 2 readable_restitution, e above: continuous, so that a
  // finite-difference Jacobian sees no step where a pair starts to rebound
  if (e <= readable_restitution) return 0.0;
  return e < 2.0 * readable_restitution ? 2.0 * (e - readable_restitution) : e;
}

double restitution(const Case& c, double v0) {
  // the closed form where it applies, else the reference solver
  const bool closed_form = !unsupported(c, SolverKind::closed_form);
  return camera_reading(closed_form ? solve_closed_form(c, v0).e : solve_reference(c, v0).e);
}

namespace {

/// Gauss-Hermite nodes and weights for E[g(V)], V ~ N(0, 1): GSL's fixed rule for the weight
/// exp(-x^2), rescaled (x -> sqrt 2 x, w -> w / sqrt pi), ascending in x.
struct StandardNormalRule {
  std::vector<double> x, w;
  explicit StandardNormalRule(std::size_t n) {
    const std::unique_ptr<gsl_integration_fixed_workspace, decltype(&gsl_integration_fixed_free)> rule(
        gsl_integration_fixed_alloc(gsl_integration_fixed_hermite, n, 0.0, 1.0, 0.0, 0.0), gsl_integration_fixed_free);
    if (!rule) throw std::runtime_error("gsl_integration_fixed_alloc failed");
    const double* nodes = gsl_integration_fixed_nodes(rule.get());
    const double* weights = gsl_integration_fixed_weights(rule.get());
    std::vector<std::pair<double, double>> rows;
    for (std::size_t k = 0; k < gsl_integration_fixed_n(rule.get()); ++k) {
      rows.emplace_back(std::sqrt(2.0) * nodes[k], weights[k] / std::sqrt(std::numbers::pi));
    }
    std::sort(rows.begin(), rows.end());
    for (const auto& [node, weight] : rows) {
      x.push_back(node);
      w.push_back(weight);
    }
  }
};

/// e at each node's speed v0 + v0_sigma x_k, from the fastest node down: once a node sticks,
/// the slower ones stick too (the forces that hold a pair do not weaken as it slows), and their
/// solves, the costliest near St_c (a stick is followed to its time limit by the reference
/// solver), are skipped.
std::vector<double> node_restitutions(const Case& c, double v0, double v0_sigma, const StandardNormalRule& rule) {
  std::vector<double> f(rule.x.size(), 0.0);
  for (std::size_t k = f.size(); k-- > 0;) {
    f[k] = restitution(c, std::max(v0 + v0_sigma * rule.x[k], 1e-3 * v0));
    if (f[k] == 0.0) break;
  }
  return f;
}

/// Twelve nodes for the quantile (outermost at 5.5, 0.6-0.8 apart inside 3): the tail of f(V)
/// beyond a stick, where a measured rebound below St_c finds its probability, needs more than
/// the seven of the moments (twenty moved the test's pull spread from 1.045 to 1.029 at 1.3
/// times the cost).
constexpr std::size_t quantile_nodes = 12;

/// Quantiles beyond this many standard deviations are held there (Phi^-1 of a CDF within
/// rounding of 0 or 1).
constexpr double quantile_cap = 30.0;

}  // namespace

SpeedSpread speed_spread(const Case& c, double v0, double v0_sigma) {
  static const StandardNormalRule rule(7);
  const std::vector<double> f = node_restitutions(c, v0, v0_sigma, rule);
  SpeedSpread s;
  for (std::size_t k = 0; k < f.size(); ++k) s.mean += rule.w[k] * f[k];
  for (std::size_t k = 0; k < f.size(); ++k) {
    s.variance += rule.w[k] * (f[k] - s.mean) * (f[k] - s.mean);
    s.covariance += rule.w[k] * (f[k] - s.mean) * v0_sigma * rule.x[k];
  }
  return s;
}

double quantile_pull(const Case& c, const Measurement& m) {
  static const StandardNormalRule rule(quantile_nodes);
  const std::vector<double> f = node_restitutions(c, m.v0, m.v0_sigma, rule);
  const double se = m.e_sigma, sv = m.v0_sigma / m.v0;
  // e's error at a known speed: all of e_sigma, or for a tracked ratio the rebound speed's share
  // (e_sigma^2 = s^2 + e^2 (v0_sigma / v0)^2), not below half of e_sigma
  const double s2 = m.e_error == ErrorModel::ratio ? se * se - m.e * m.e * sv * sv : se * se;
  const double s = std::sqrt(std::max(s2, 0.25 * se * se));
  double below = 0.0, above = 0.0;  // P(e' <= e) and P(e' > e), each summed for its own tail's accuracy
  for (std::size_t k = 0; k < f.size(); ++k) {
    const double v = m.v0 + m.v0_sigma * rule.x[k];
    const double g = m.e_error == ErrorModel::ratio ? f[k] * std::max(v, 1e-3 * m.v0) / m.v0 : f[k];
    const double z = (m.e - g) / s;
    below += rule.w[k] * gsl_cdf_ugaussian_P(z);
    above += rule.w[k] * gsl_cdf_ugaussian_Q(z);
  }
  const double c_at_e =
      below < above ? gsl_cdf_ugaussian_Pinv(std::max(below, 1e-300)) : gsl_cdf_ugaussian_Qinv(std::max(above, 1e-300));
  const double c_clamped = std::clamp(c_at_e, -quantile_cap, quantile_cap);
  if (m.e != 0.0) return c_clamped;
  // e read exactly 0 (a stick, or a tracked rebound clipped there) is censored: it says only
  // that e' <= 0, probability F(0) = Phi(c) (c = c_clamped). Its pull is minus the root of E[Z^2 | Z <= c], so
  // that censored and measured points alike add 1 to chi^2 on average when the model is right
  // (P(Z <= c) E[Z^2 | Z <= c] + P(Z > c) E[Z^2 | Z > c] = 1), smooth in c
  // (phi / Phi stays representable over the clamped range: Phi(-30) ~ 5e-198)
  const double inverse_mills = gsl_ran_ugaussian_pdf(c_clamped) / gsl_cdf_ugaussian_P(c_clamped);
  return -std::sqrt(std::max(1.0 - c_clamped * inverse_mills, 0.0));
}

double predict(const DataSet& data, std::size_t i, const ModelSpec& spec, const std::vector<double>& theta) {
  const Measurement& m = data.points.at(i);
  const Case c = point_case(data, i, spec, theta);
  if (i < spec.near_stick_sigma.size() && spec.near_stick_sigma[i] > 0.0) {
    return m.e - spec.near_stick_sigma[i] * quantile_pull(c, m);
  }
  return restitution(c, m.v0);
}

}  // namespace pendular::validation
