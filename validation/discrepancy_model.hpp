#pragma once
/// The models the discrepancy workflow fits: a baseline minimum-separation criterion
/// with its free parameters, optionally candidate effects of the catalogue with their strengths,
/// and per-series nuisance offsets of viscosity and film thickness. Every parameter is a
/// logarithm, so strengths stay positive and "off" is the model without the effect.
#include <cstddef>
#include <string>
#include <vector>

#include "src/effects.hpp"
#include "validation/measured_data.hpp"

namespace pendular::validation {

enum class Baseline { glass_transition, constant };
Baseline parse_baseline(const std::string& name);
std::string to_string(Baseline b);

/// One candidate of the catalogue as the workflow fits it: its strength (what
/// `[model.effects]` gets, or for `roughness` the factor c_R on each row's own roughness, so
/// h_min = max(c_R Ra, h_gt)), the range where a fitted strength is physically plausible, and
/// the range of strengths the screening scans.
struct Candidate {
  std::string id;
  std::string strength;  ///< symbol of the strength
  std::string unit;
  double plausible_lo, plausible_hi;
  double scan_lo, scan_hi;
  std::string signature;   ///< one line: what it does to e(St)
  const EffectSpec* spec;  ///< its row in effect_specs
};

/// The candidates: the rows of effect_specs listed in the catalogue, in their order.
const std::vector<Candidate>& catalogue();
/// The candidate with this id; throws InputError naming the id and the allowed ones.
const Candidate& find_candidate(const std::string& id);
/// A comma-separated list of ids ("all" or empty: the whole catalogue), without repeats.
std::vector<const Candidate*> parse_candidates(const std::string& list);

/// The measured points with their groups: series (for offsets and cross-validation) and
/// roughness classes (one h_min each for the constant baseline).
struct DataSet {
  std::vector<Measurement> points;
  std::vector<std::string> series;     ///< names, in order of first appearance
  std::vector<std::size_t> series_of;  ///< per point
  std::vector<double> classes;         ///< distinct roughness values, ascending
  std::vector<std::size_t> class_of;   ///< per point
};
DataSet make_data_set(std::vector<Measurement> points);

/// What one series' points span: its first point, how many, and the ranges of v0 and e.
struct SeriesSpan {
  std::size_t first = 0;
  int count = 0;
  double v0_min = 0.0, v0_max = 0.0, e_min = 0.0, e_max = 0.0;
};
SeriesSpan series_span(const DataSet& data, std::size_t series);

/// The parameter layout of one model:
/// [baseline | ln strength per effect, in the order added | (ln mu, ln h0) offset per series].
struct ModelSpec {
  Baseline baseline = Baseline::glass_transition;
  std::size_t class_count = 1;            ///< constant baseline: one ln h_min per roughness class
  std::vector<const Candidate*> effects;  ///< the candidates added (none, one, or a second after one)
  std::size_t series_count = 0;
  double rtol = 1e-9;  ///< of the reference solver (synthetic truth uses 1e-12)
  /// Per point: 0, or for a point near a stick the sigma through which its pull is its quantile
  /// residual (predict). Set once from the baseline's fit (empty: none); every model built on
  /// the baseline inherits it, so all are compared alike.
  std::vector<double> near_stick_sigma;

  [[nodiscard]] std::size_t baseline_count() const { return baseline == Baseline::glass_transition ? 1 : class_count; }
  /// The strength of effect j (default: the one added last).
  [[nodiscard]] std::size_t strength_index(std::size_t j) const { return baseline_count() + j; }
  [[nodiscard]] std::size_t strength_index() const { return baseline_count() + effects.size() - 1; }
  [[nodiscard]] std::size_t global_count() const { return baseline_count() + effects.size(); }
  [[nodiscard]] std::size_t viscosity_index(std::size_t s) const { return global_count() + 2 * s; }
  [[nodiscard]] std::size_t film_index(std::size_t s) const { return global_count() + 2 * s + 1; }
  [[nodiscard]] std::size_t size() const { return global_count() + 2 * series_count; }
  /// "glass-transition", "glass-transition + capillary", "glass-transition + roughness + capillary"
  [[nodiscard]] std::string name() const;
  [[nodiscard]] std::string parameter_name(std::size_t k, const DataSet& data) const;
};

ModelSpec baseline_spec(Baseline b, const DataSet& data);
/// spec with candidate c added after its effects (its strength before the series offsets).
ModelSpec with_effect(ModelSpec spec, const Candidate& c);

/// The case of point i under the parameters theta (size spec.size()).
Case point_case(const DataSet& data, std::size_t i, const ModelSpec& spec, const std::vector<double>& theta);

/// e below this is read as 0 (a pair leaving at under 1 % of its impact speed: below the noise
/// of every tracking design here), with a linear ramp from it to twice it.
inline constexpr double readable_restitution = 0.01;

/// How the workflow reads a model's e: camera_reading(e) = 0 for e <= readable_restitution, 2 (e -
/// readable_restitution) up to 2 readable_restitution, e above. The same for every model, so that a time limit a
/// candidate needs (near St_c) puts nothing of its own into the candidate's signature.
double camera_reading(double e);

/// e of an arbitrary case at v0 as read (closed form without effects and time limit, the
/// reference solver otherwise).
double restitution(const Case& c, double v0);

/// How e(v0) moves over a point's own v0 error, without linearising it: the mean and variance of
/// f(V) and its covariance with V for V ~ N(v0, v0_sigma^2), by seven-node Gauss-Hermite
/// quadrature (GSL's fixed rule; exact for polynomials to degree 13). Where e(v0) is straight
/// over +-3 v0_sigma they are f(v0), f'^2 v0_sigma^2 and f' v0_sigma^2; near St_c, where e(v0)
/// bends from 0 within the point's error, they are the real ones (the linearised slope can be 0
/// just below St_c and collapse the error to e_sigma, and e at the measured v0 be a stick while
/// the pair at the speeds the point's error allows rebounds on average).
struct SpeedSpread {
  double mean = 0.0, variance = 0.0, covariance = 0.0;
};
SpeedSpread speed_spread(const Case& c, double v0, double v0_sigma);

/// A point near a stick, marginalised over its true speed: the quantile of the measured e
/// under the model's predictive distribution, F(e) = sum_k w_k Phi((e - g_k) / s) over a
/// 12-node Gauss-Hermite rule in V ~ N(v0, v0_sigma^2), with g_k = f(V_k) (e measured apart from
/// v0) or f(V_k) V_k / v0 (a tracked ratio: the rebound speed divided by the measured v0) and s
/// the error e has at a known speed; returned as Phi^-1(F). A standard normal variate when the
/// model is right, however far from Gaussian f(V) is across the stick (a measured rebound below
/// the model's St_c is as likely as the speeds that reach St_c, not a 9-sigma miss of a mean near 0):
/// the quantile residual of Dunn & Smyth (1996, J. Comput. Graph. Stat. 5, 236).
/// Precondition: m.v0_sigma > 0 and m.e_sigma > 0 (near_stick_points marks no other point).
double quantile_pull(const Case& c, const Measurement& m);

/// e of point i as the model predicts it: at its measured v0 by the same rule, or for a point
/// near a stick (spec.near_stick_sigma[i] > 0) the value e - sigma_i quantile_pull, so that the
/// point's pull (e - prediction) / sigma_i, in every fit, screen and held-out gap, is its
/// quantile residual.
double predict(const DataSet& data, std::size_t i, const ModelSpec& spec, const std::vector<double>& theta);

}  // namespace pendular::validation
