// The discrepancy workflow on synthetic data whose truth it does not share (the
// reference at rtol 1e-12 against fits at 1e-9, hidden per-series offsets, tracking noise):
// clean data name nothing, each hidden catalogue effect is named on a design that can reveal
// it, the gap on held-out series shrinks to about the noise, an effect outside the catalogue is
// not given a confident wrong name, and the seed's story names roughness. The designs are the
// files in validation/designs (README, "Discrepancy workflow").
#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "pendular/errors.hpp"
#include "validation/discrepancy.hpp"
#include "validation/synthesize.hpp"

using namespace pendular;
using namespace pendular::validation;

namespace {

std::string design_path(const std::string& name) {
  return std::string(PENDULAR_SOURCE_DIR) + "/validation/designs/" + name + ".toml";
}

DiscrepancySettings fast_settings(Baseline b) {
  DiscrepancySettings s;
  s.baseline = b;
  s.draws = 4000;           // the 96 % quantile to about +-0.2 in chi2: enough at these margins
  s.gp_correction = false;  // the Gaussian-process correction has its own test
  return s;
}

DiscrepancyResult analyse_design(const std::string& name, std::uint64_t seed, const DiscrepancySettings& s) {
  Design d = read_design(design_path(name));
  d.seed = seed;
  return analyse(make_data_set(synthesize(d)), s);
}

double confusion(const DiscrepancyResult& r, const std::string& a, const std::string& b) {
  std::size_t ia = r.candidates.size(), ib = r.candidates.size();
  for (std::size_t k = 0; k < r.candidates.size(); ++k) {
    if (r.candidates[k].id == a) ia = k;
    if (r.candidates[k].id == b) ib = k;
  }
  if (ia == r.candidates.size() || ib == r.candidates.size()) return std::nan("");  // fails every comparison
  return r.confusion[ia][ib];
}

/// Hides `effect` in the design's data for three seeds: named correctly in at least two; any
/// other name only for an effect the workflow reports as confusable with it (|C| > confusable_correlation) or in
/// an ambiguous set that holds it; the gap after below the gap before and near the noise.
void expect_named(const std::string& effect, const std::string& design, Baseline baseline) {
  int correct = 0;
  for (std::uint64_t seed : {11u, 12u, 13u}) {
    const DiscrepancyResult r = analyse_design(design, seed, fast_settings(baseline));
    SCOPED_TRACE(effect + " seed " + std::to_string(seed) + ": " + r.decision);
    EXPECT_TRUE(r.discrepancy);
    EXPECT_LE(r.effects.size(), 1u) << "a second effect named in data with one";
    if (r.effect && *r.effect == effect) {
      ++correct;
      ASSERT_TRUE(r.gap_after.has_value());
      EXPECT_LT(*r.gap_after, r.gap_before);
      // held-out chi2 per point of 30 points from 3 series: 1 at the noise, +-0.4 by chance
      EXPECT_LT(*r.gap_after, 1.6);
    } else if (r.effect) {
      EXPECT_GT(std::abs(confusion(r, effect, *r.effect)), confusable_correlation)
          << "confident wrong name " << *r.effect;
    } else if (r.decision == "ambiguous") {
      EXPECT_NE(std::find(r.ambiguous_set.begin(), r.ambiguous_set.end(), effect), r.ambiguous_set.end());
    }
  }
  EXPECT_GE(correct, 2);
}

}  // namespace

TEST(Discrepancy, CleanDataNameNoEffect) {
  // 20 clean data sets: at a 5 % family-wise rate one false alarm is expected; naming needs the
  // alarm and more, so at most one named (5 %) and the gap at the noise
  int named = 0, alarms = 0;
  double gap = 0.0;
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    const DiscrepancyResult r = analyse_design("clean", seed, fast_settings(Baseline::glass_transition));
    named += r.effect ? 1 : 0;
    alarms += r.discrepancy ? 1 : 0;
    gap += r.gap_before / 20.0;
  }
  EXPECT_LE(named, 1);
  EXPECT_LE(alarms, 3);  // binomial(20, 0.05): P(> 3) = 1.6 %
  // mean held-out chi2 per point of 20 x 30 points: at the noise, 1 (stuck points, e = 0
  // measured and modelled, are no degrees of freedom and are not counted; the offset priors,
  // wider than the truth's 2 % and 3 %, pull it a little below 1)
  EXPECT_LT(gap, 1.25);
  EXPECT_GT(gap, 0.75);
}

TEST(Discrepancy, NamesRoughnessTheSeedsStory) {
  const DiscrepancyResult r = analyse_design("seed-story", 2026, fast_settings(Baseline::glass_transition));
  ASSERT_EQ(r.decision, "named");
  EXPECT_EQ(*r.effect, "roughness");
  // h_min = max(c_R Ra, h_gt) with the truth's c_R = 1
  const CandidateScore* rough = nullptr;
  for (const auto& c : r.candidates) {
    if (c.id == "roughness") rough = &c;
  }
  ASSERT_NE(rough, nullptr);
  EXPECT_LT(rough->strength_se, 0.2);  // 48 points pin c_R to a few per cent
  EXPECT_NEAR(rough->strength, 1.0, 3.0 * rough->strength_se);
  EXPECT_LT(*r.gap_after, r.gap_before / 10.0);
}

TEST(Discrepancy, NamesCapillary) { expect_named("capillary", "capillary", Baseline::glass_transition); }
TEST(Discrepancy, NamesBarus) { expect_named("barus", "barus", Baseline::constant); }
TEST(Discrepancy, NamesEhd) { expect_named("ehd", "ehd", Baseline::constant); }
TEST(Discrepancy, NamesEdryVelocity) { expect_named("edry-velocity", "edry-velocity", Baseline::glass_transition); }
TEST(Discrepancy, NamesCavitation) { expect_named("cavitation", "cavitation", Baseline::glass_transition); }
TEST(Discrepancy, NamesLiquidInertia) { expect_named("liquid-inertia", "liquid-inertia", Baseline::glass_transition); }
TEST(Discrepancy, NamesBridgeStretch) { expect_named("bridge-stretch", "bridge-stretch", Baseline::glass_transition); }
TEST(Discrepancy, NamesRoughnessOnRoughSeries) { expect_named("roughness", "roughness", Baseline::glass_transition); }

TEST(Discrepancy, TwoEffectsAreNotLeftAtOne) {
  // asperity contact on two rough series and a capillary bridge on every series: neither alone
  // fits, so after the first is named (or fitted) its residuals must be screened again, the
  // second must pass that screen, and the pair must be named with the gap falling in two steps
  // (one seed here; the study in validation/studies names the pair in 15 of 15 seeds)
  // The library without barus and cavitation keeps the test to ~15 s (their refits need the
  // reference solver); the study runs the full library.
  DiscrepancySettings s = fast_settings(Baseline::glass_transition);
  s.candidates = parse_candidates("roughness,capillary,ehd,edry-velocity,bridge-stretch,liquid-inertia");
  for (std::uint64_t seed : {11u}) {
    const DiscrepancyResult r = analyse_design("roughness-and-capillary", seed, s);
    SCOPED_TRACE("seed " + std::to_string(seed) + ": " + r.decision);
    EXPECT_TRUE(r.discrepancy);
    ASSERT_TRUE(r.second_look.has_value());
    EXPECT_EQ(r.second_look->after, "roughness");
    const auto capillary = std::find_if(r.second_look->candidates.begin(), r.second_look->candidates.end(),
                                        [](const CandidateScore& c) { return c.id == "capillary"; });
    ASSERT_NE(capillary, r.second_look->candidates.end());
    EXPECT_TRUE(capillary->passes) << "statistic " << capillary->screen_statistic << ", threshold "
                                   << r.second_look->threshold;
    // the truth is one the pair can represent (every series' Ra, c_R = 1): named, in two steps
    ASSERT_EQ(r.decision, "named");
    EXPECT_EQ(r.effects, (std::vector<std::string>{"roughness", "capillary"}));
    ASSERT_TRUE(r.gap_after_first && r.gap_after && r.final_model);
    EXPECT_LT(*r.gap_after_first, r.gap_before);
    EXPECT_LT(*r.gap_after, *r.gap_after_first);
    EXPECT_LT(*r.gap_after, 1.6);  // held-out chi2 per point of 50 points: 1 at the noise
    const std::size_t c_R = r.final_model->parameter_names.size() > 1 ? 1 : 0;
    EXPECT_EQ(r.final_model->parameter_names[c_R], "ln c_R");
    EXPECT_NEAR(std::exp(r.final_model->theta[c_R]), 1.0,
                3.0 * std::exp(r.final_model->theta[c_R]) * r.final_model->theta_se[c_R]);  // 3 standard errors
  }
}

TEST(Discrepancy, EffectOutsideTheLibraryIsNotConfidentlyNamed) {
  // a velocity-dependent dry restitution hidden in the data, and a library without it: a
  // discrepancy, and in most data sets unexplained or ambiguous rather than a wrong name
  DiscrepancySettings s = fast_settings(Baseline::glass_transition);
  s.candidates = parse_candidates("roughness,capillary,barus,ehd,cavitation,bridge-stretch,liquid-inertia");
  int honest = 0;
  for (std::uint64_t seed : {11u, 12u, 13u}) {
    const DiscrepancyResult r = analyse_design("edry-velocity", seed, s);
    EXPECT_TRUE(r.discrepancy);
    honest += (r.decision == "unexplained" || r.decision == "ambiguous") ? 1 : 0;
  }
  EXPECT_GE(honest, 2);
}

TEST(Discrepancy, EffectOutsideTheCatalogueIsNotConfidentlyNamed) {
  // a shear-thinning film, a model term no candidate of the catalogue has: a discrepancy, and in
  // most data sets unexplained or ambiguous; a confident name in at most one of three
  int honest = 0, named = 0;
  for (std::uint64_t seed : {11u, 12u, 13u}) {
    const DiscrepancyResult r = analyse_design("shear-thinning", seed, fast_settings(Baseline::glass_transition));
    SCOPED_TRACE("seed " + std::to_string(seed) + ": " + r.decision);
    EXPECT_TRUE(r.discrepancy);
    honest += (r.decision == "unexplained" || r.decision == "ambiguous") ? 1 : 0;
    named += r.effect ? 1 : 0;
  }
  EXPECT_GE(honest, 2);
  EXPECT_LE(named, 1);
}

TEST(Discrepancy, AmbiguousDataProposeTheMeasurementThatSeparates) {
  // cavitation data (seed 102, a study seed) on which cavitation and roughness both explain the
  // misfit within the margin: ambiguous, with the measurement where their fitted models differ
  // most. The two e it reports are recomputed here from each candidate's fitted parameters.
  Design d = read_design(design_path("cavitation"));
  d.seed = 102;
  const DataSet data = make_data_set(synthesize(d));
  const DiscrepancyResult r = analyse(data, fast_settings(Baseline::glass_transition));
  ASSERT_EQ(r.decision, "ambiguous");
  ASSERT_EQ(r.ambiguous_set.size(), 2u);
  ASSERT_TRUE(r.separating.has_value());
  const SeparatingMeasurement& m = *r.separating;
  EXPECT_EQ(m.first, r.ambiguous_set[0]);
  EXPECT_EQ(m.second, r.ambiguous_set[1]);
  EXPECT_GT(m.separation, 2.0);  // a measurement that tells them apart at more than 2 sigma
  std::size_t series = data.series.size();
  for (std::size_t s = 0; s < data.series.size(); ++s) {
    if (data.series[s] == m.series) series = s;
  }
  ASSERT_LT(series, data.series.size());
  const ModelSpec base = baseline_spec(Baseline::glass_transition, data);
  for (const auto& [id, e] : {std::pair{m.first, m.e_first}, std::pair{m.second, m.e_second}}) {
    const CandidateScore* c = nullptr;
    for (const auto& k : r.candidates) {
      if (k.id == id) c = &k;
    }
    ASSERT_NE(c, nullptr);
    const std::size_t first = series_span(data, series).first;
    Case x = point_case(data, first, with_effect(base, find_candidate(id)), c->theta);
    // the proposed nominal viscosity and film, with this model's own offsets for the series
    x.liquid.viscosity *= m.viscosity / data.points[first].collision.liquid.viscosity;
    x.liquid.film_thickness *= m.film_thickness / data.points[first].collision.liquid.film_thickness;
    x.model.roughness = std::min(x.model.roughness, 0.95 * x.liquid.film_thickness);
    x.model.effects.roughness = std::min(x.model.effects.roughness, 0.95 * x.liquid.film_thickness);
    // the same solve but for one ulp in mu and h0 from the ratios, which can move CVODE at its rtol 1e-9
    EXPECT_NEAR(restitution(x, m.v0), e, 1e-8) << id;
  }
}

TEST(Discrepancy, GpCorrectedGapIsAtMostTheGapBefore) {
  DiscrepancySettings s = fast_settings(Baseline::glass_transition);
  s.gp_correction = true;
  const DiscrepancyResult r = analyse_design("seed-story", 2026, s);
  ASSERT_TRUE(r.gap_gp.has_value());
  // the seed story's baseline misses roughness by far (gap ~38): a process fitted to the other
  // series' residuals predicts much of a held-out series' misfit
  EXPECT_LE(*r.gap_gp, r.gap_before);
  EXPECT_GT(*r.gap_gp, 0.3);
}

TEST(Discrepancy, BadInputIsRefusedByName) {
  EXPECT_THROW(parse_candidates("roughness,colour"), InputError);
  EXPECT_THROW(parse_candidates("roughness,roughness"), InputError);
  EXPECT_THROW(parse_baseline("max"), InputError);
  Design d = read_design(design_path("clean"));
  auto rows = synthesize(d);
  auto message_of = [](const std::vector<Measurement>& points) {
    try {
      analyse(make_data_set(points), fast_settings(Baseline::glass_transition));
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  rows.resize(4);  // too few points for the baseline and its offsets
  EXPECT_NE(message_of(rows).find("4 points are too few"), std::string::npos) << message_of(rows);
  rows = synthesize(d);
  for (auto& m : rows) {
    if (m.series == rows.front().series) m.v0 = rows.front().v0;  // a series at one speed
  }
  EXPECT_NE(message_of(rows).find("whose v0 and e vary"), std::string::npos) << message_of(rows);
}

TEST(Discrepancy, ThresholdMatchesTheClosedFormNull) {
  // one signature of norm a: P(2 a Z - a^2 > c) = Q((c + a^2) / (2 a)), so c = 2 a z_(1-alpha) - a^2;
  // two orthogonal ones: each at the level 1 - sqrt(1 - alpha)
  const double a = 2.0, alpha = 0.04;
  Eigen::VectorXd u = Eigen::VectorXd::Zero(30), w = Eigen::VectorXd::Zero(30);
  u(3) = a;
  w(7) = a;
  const double z1 = 1.750686;  // z_(0.96)
  const double z2 = 2.049552;  // z_(sqrt(0.96)) = z_(0.979796)
  // 200 000 draws: the quantile's Monte-Carlo error is about 0.02 in chi2 here
  EXPECT_NEAR(screen_threshold({u}, alpha, 200000, 3), 2.0 * a * z1 - a * a, 0.05);
  EXPECT_NEAR(screen_threshold({u, w}, alpha, 200000, 3), 2.0 * a * z2 - a * a, 0.05);
  // a second copy of the same signature changes nothing (perfectly confusable candidates)
  EXPECT_NEAR(screen_threshold({u, u}, alpha, 200000, 3), 2.0 * a * z1 - a * a, 0.05);
}

TEST(Discrepancy, EffectiveSigmaOfIndependentErrorsIsTheirSpread) {
  // 400 collisions whose e is measured apart from v0 (e = f(v0_true) + noise, v0 read with its
  // own noise): with e_error = independent the pulls have unit spread, and read as tracked ratios
  // the sigma is wrong (here on the steep part of e(v0), where the covariance term is large)
  Design d = read_design(design_path("clean"));
  d.series.resize(1);
  d.series[0].points = 400;
  d.series[0].v0_min = d.series[0].v0_max = 0.45;
  d.noise.viscosity_offset = d.noise.film_offset = 0.0;
  std::vector<Measurement> points = synthesize(d);
  DataSet probe = make_data_set(points);
  ModelSpec spec = baseline_spec(Baseline::glass_transition, probe);
  std::vector<double> theta(spec.size(), 0.0);
  theta[0] = std::log(d.series[0].collision.model.glass_transition_pressure);
  std::mt19937_64 rng(11);
  std::normal_distribution<double> normal;
  for (Measurement& m : points) {
    const Case c = point_case(probe, 0, spec, theta);
    const double v0_true = 0.45;
    m.e = restitution(c, v0_true) + m.e_sigma * normal(rng);
    m.v0 = v0_true + m.v0_sigma * normal(rng);
    m.e_error = ErrorModel::independent;
  }
  const DataSet data = make_data_set(points);
  const auto sigma = effective_sigmas(data, spec, theta);
  double sum2 = 0.0;
  for (std::size_t i = 0; i < data.points.size(); ++i) {
    const double pull = (data.points[i].e - predict(data, i, spec, theta)) / sigma[i];
    sum2 += pull * pull;
  }
  EXPECT_NEAR(std::sqrt(sum2 / 400.0), 1.0, 0.1);  // SE of a standard deviation from 400 draws: 0.035
  for (Measurement& m : points) m.e_error = ErrorModel::ratio;
  const auto ratio_sigma = effective_sigmas(make_data_set(points), spec, theta);
  double ratio2 = 0.0;
  for (std::size_t i = 0; i < data.points.size(); ++i) {
    const double pull = (data.points[i].e - predict(data, i, spec, theta)) / ratio_sigma[i];
    ratio2 += pull * pull;
  }
  // read as ratios, sigma gains the (positive, e and f' > 0) covariance term: over-stated, pulls
  // of spread ~0.86, more than 2 SE below 1
  EXPECT_LT(std::sqrt(ratio2 / 400.0), 0.92);
}

TEST(Discrepancy, EffectiveSigmaCoversTheBendOfEAtStc) {
  // a point just below the model's critical speed: e(v0) is flat at 0 there, so the linearised
  // slope is 0 and its sigma would be e_sigma alone; the spread of e over the point's own v0 error
  // (part of it above v0_c, where e rises) is not
  Design d = read_design(design_path("clean"));
  d.series.resize(1);
  d.series[0].points = 1;
  const double v0_c = 0.3475514826064449;  // stainless-steel-smooth at P_gt = 400 MPa (pendular critical)
  d.series[0].v0_min = d.series[0].v0_max = 0.995 * v0_c;
  d.noise.viscosity_offset = d.noise.film_offset = 0.0;
  std::vector<Measurement> points = synthesize(d);
  points[0].v0 = 0.995 * v0_c;
  points[0].v0_sigma = 0.02 * v0_c;
  points[0].e_sigma = 0.01;
  const DataSet data = make_data_set(points);
  ModelSpec spec = baseline_spec(Baseline::glass_transition, data);
  std::vector<double> theta(spec.size(), 0.0);
  theta[0] = std::log(4e8);
  ASSERT_EQ(predict(data, 0, spec, theta), 0.0);  // below St_c: the model sticks
  const double sigma = effective_sigmas(data, spec, theta)[0];
  // linearised (slope 0 at a stick) sigma would be e_sigma exactly; the nodes above v0_c, where
  // e rises (read as a camera reads it), add a spread of about 0.013 (measured 0.0163 in all)
  EXPECT_GT(sigma, 1.3 * points[0].e_sigma);
  EXPECT_LT(sigma, 0.2);  // and no more than e itself reaches there
}

TEST(Discrepancy, PullNearStcIsMarginalisedOverTheSpeedError) {
  // 800 collisions with true speeds spread evenly over +-12 % of the critical speed (+-6 speed
  // errors: a flat prior on the true speed across each point's error), measured with independent
  // Gaussian errors in v0 and e (drawn here, unclipped, so that nothing but the speed error acts).
  // Conditioned on a measured v0 within 1.5 errors below v0_c, e at the measured speed is 0 while
  // the pairs, some faster than measured, rebound on average: their pulls at the measured v0 sit
  // high. Marginalised over the speed error (the points the workflow marks near the stick: the
  // quantile of e under the predictive distribution), the pulls of every marked point are
  // standard normal
  Design d = read_design(design_path("clean"));
  d.series.resize(1);
  d.series[0].points = 800;
  d.noise.viscosity_offset = d.noise.film_offset = 0.0;
  std::vector<Measurement> points = synthesize(d);
  const DataSet truth = make_data_set(points);
  ModelSpec spec = baseline_spec(Baseline::glass_transition, truth);
  std::vector<double> theta(spec.size(), 0.0);
  theta[0] = std::log(d.series[0].collision.model.glass_transition_pressure);
  // the speed below which the workflow reads e as 0 (bisection; a little above St_c's speed,
  // 0.3476 m/s, where e first reaches readable_restitution)
  double lo = 0.3, hi = 0.4;
  for (int k = 0; k < 50; ++k) {
    const double mid = 0.5 * (lo + hi);
    (restitution(point_case(truth, 0, spec, theta), mid) == 0.0 ? lo : hi) = mid;
  }
  const double v0_c = hi;
  const double v0_sigma = 0.02 * v0_c, e_sigma = 0.004;
  std::mt19937_64 rng(7);
  std::normal_distribution<double> unit;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const double v_true = v0_c * (0.88 + 0.24 * static_cast<double>(i) / static_cast<double>(points.size() - 1));
    points[i].v0 = v_true + v0_sigma * unit(rng);
    points[i].e = restitution(point_case(truth, i, spec, theta), v_true) + e_sigma * unit(rng);
    points[i].v0_sigma = v0_sigma;
    points[i].e_sigma = e_sigma;
    points[i].e_error = ErrorModel::independent;
  }
  const DataSet data = make_data_set(points);
  const std::vector<double> sigma = effective_sigmas(data, spec, theta);
  ModelSpec marginal = spec;
  const std::vector<bool> near_points = near_stick_points(data, spec, theta);
  marginal.near_stick_sigma.assign(near_points.size(), 0.0);
  for (std::size_t i = 0; i < near_points.size(); ++i) marginal.near_stick_sigma[i] = near_points[i] ? sigma[i] : 0.0;
  double at_measured = 0.0, over_error = 0.0, sum = 0.0, sum2 = 0.0;
  int below = 0, near = 0;
  for (std::size_t i = 0; i < data.points.size(); ++i) {
    const double v0 = data.points[i].v0;
    const bool straddles = std::abs(v0 - v0_c)<2.9 * v0_sigma, clear = std::abs(v0 - v0_c)> 3.1 * v0_sigma;
    if (straddles) {
      EXPECT_TRUE(near_points[i]) << "v0 = " << v0;
    }
    if (clear) {
      EXPECT_FALSE(near_points[i]) << "v0 = " << v0;
    }
    if (!near_points[i]) continue;
    ++near;
    const double pull = (data.points[i].e - predict(data, i, marginal, theta)) / sigma[i];
    sum += pull;
    sum2 += pull * pull;
    if (v0 >= v0_c || v0 < v0_c - 1.5 * v0_sigma) continue;
    ++below;
    at_measured += (data.points[i].e - predict(data, i, spec, theta)) / sigma[i];
    over_error += pull;
  }
  ASSERT_GT(below, 50);
  EXPECT_LT(near, 520);  // the marking is local: 3 speed errors either side of v0_c, half the points
  // seed 7: below the stick mean pulls 0.41 at the measured v0 and 0.01 marginalised (92 points,
  // SE 0.10); over the 400 marked points mean -0.01, spread 1.04
  const double se = 1.0 / std::sqrt(static_cast<double>(below));  // of a mean pull of unit spread
  EXPECT_GT(at_measured / below, 3.0 * se);                       // e at the measured v0: biased high
  EXPECT_NEAR(over_error / below, 0.0, 2.0 * se);                 // marginalised: not
  const double mean = sum / near, spread = std::sqrt(sum2 / near - mean * mean);
  EXPECT_NEAR(mean, 0.0, 3.0 / std::sqrt(static_cast<double>(near)));
  EXPECT_NEAR(spread, 1.0, 0.1);  // standard normal quantiles: 400 draws give a 3.5 % sd
  // the same collisions tracked as synthesize tracks them: e = v_f / v0 with the rebound speed's
  // own error, clipped at 0 (a clipped e is censored). The marked points' pulls add 1 to chi^2 on
  // average, the censored ones among them included
  std::vector<Measurement> tracked = points;
  for (std::size_t i = 0; i < tracked.size(); ++i) {
    const double v_true = v0_c * (0.88 + 0.24 * static_cast<double>(i) / static_cast<double>(points.size() - 1));
    tracked[i].v0 = v_true + v0_sigma * unit(rng);
    const double vf = restitution(point_case(truth, i, spec, theta), v_true) * v_true + v0_sigma * unit(rng);
    tracked[i].e = std::clamp(vf / tracked[i].v0, 0.0, 1.0);
    tracked[i].e_sigma = v0_sigma * std::sqrt(1.0 + tracked[i].e * tracked[i].e) / tracked[i].v0;
    tracked[i].e_error = ErrorModel::ratio;
  }
  const DataSet ratio = make_data_set(tracked);
  const std::vector<double> ratio_sigma = effective_sigmas(ratio, spec, theta);
  const std::vector<bool> ratio_near = near_stick_points(ratio, spec, theta);
  ModelSpec ratio_marginal = spec;
  ratio_marginal.near_stick_sigma.assign(ratio_near.size(), 0.0);
  double chi2 = 0.0;
  int marked = 0, censored = 0;
  for (std::size_t i = 0; i < ratio_near.size(); ++i)
    ratio_marginal.near_stick_sigma[i] = ratio_near[i] ? ratio_sigma[i] : 0.0;
  for (std::size_t i = 0; i < ratio_near.size(); ++i) {
    if (!ratio_near[i]) continue;
    ++marked;
    censored += ratio.points[i].e == 0.0 ? 1 : 0;
    chi2 += std::pow((ratio.points[i].e - predict(ratio, i, ratio_marginal, theta)) / ratio_sigma[i], 2);
  }
  ASSERT_GT(censored, 50);
  EXPECT_NEAR(chi2 / marked, 1.0, 0.2);  // 406 marked, 117 censored (seed 7): 0.99; sd of such a mean 0.07
}

TEST(Discrepancy, EffectiveSigmaIsTheSpreadOfTheResiduals) {
  // 400 collisions at one speed on the steep part of e(v0) (no offsets): the residual e - f(v0)
  // at the measured v0, divided by the noise model's sigma (with the covariance of e = v_f / v0
  // with v0), has unit spread; the independent-errors sigma sqrt(e_sigma^2 + (f' v0_sigma)^2)
  // understates it
  Design d = read_design(design_path("clean"));
  d.series.resize(1);
  d.series[0].points = 400;
  d.series[0].v0_min = d.series[0].v0_max = 0.45;  // St_c at about 0.37 m/s
  d.noise.viscosity_offset = d.noise.film_offset = 0.0;
  const DataSet data = make_data_set(synthesize(d));
  ModelSpec spec = baseline_spec(Baseline::glass_transition, data);
  std::vector<double> theta(spec.size(), 0.0);
  theta[0] = std::log(d.series[0].collision.model.glass_transition_pressure);
  const auto sigma = effective_sigmas(data, spec, theta);
  double sum = 0.0, sum2 = 0.0, independent2 = 0.0;
  for (std::size_t i = 0; i < data.points.size(); ++i) {
    const Measurement& m = data.points[i];
    const double residual = m.e - predict(data, i, spec, theta);
    const double pull = residual / sigma[i];
    sum += pull;
    sum2 += pull * pull;
    const Case c = point_case(data, i, spec, theta);
    const double slope = (restitution(c, 1.0001 * m.v0) - restitution(c, m.v0)) / (1e-4 * m.v0);
    independent2 += residual * residual / (m.e_sigma * m.e_sigma + slope * slope * m.v0_sigma * m.v0_sigma);
  }
  const double n = static_cast<double>(data.points.size());
  const double mean = sum / n, sd = std::sqrt(sum2 / n - mean * mean);
  EXPECT_NEAR(sd, 1.0, 0.1);                     // SE of a standard deviation from 400 draws: 0.035
  EXPECT_NEAR(mean, 0.0, 0.15);                  // 3 SE
  EXPECT_GT(std::sqrt(independent2 / n), 1.15);  // the covariance term matters here
}
