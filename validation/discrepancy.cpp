#include "validation/discrepancy.hpp"

#include <algorithm>
#include <functional>
#include <cmath>
#include <limits>
#include <ostream>
#include <random>

#include <fmt/format.h>
#include <gsl/gsl_cdf.h>

#include "pendular/errors.hpp"
#include "validation/gp_correction.hpp"

namespace pendular::validation {
namespace {

using Eigen::Index;
using Eigen::MatrixXd;
using Eigen::VectorXd;

Index idx(std::size_t i) { return static_cast<Index>(i); }

void say(const DiscrepancySettings& s, const std::string& line) {
  if (s.progress) s.progress(line);
}

/// Bad input the workflow cannot analyse: too few points, series without variation.
void check_data(const DataSet& data, const ModelSpec& spec) {
  const std::size_t n = data.points.size();
  const std::size_t needed = spec.global_count() + 2 + 3;
  if (n < needed) {
    throw InputError(
        fmt::format("--data: {} points are too few to fit the {} baseline ({} parameter{}, 2 offsets "
                    "per series) and test a candidate; at least {} are needed",
                    n, to_string(spec.baseline), spec.global_count(), spec.global_count() == 1 ? "" : "s", needed));
  }
  for (std::size_t s = 0; s < data.series.size(); ++s) {
    const SeriesSpan sp = series_span(data, s);
    if (sp.count < 3 || sp.v0_max <= sp.v0_min * (1.0 + 1e-9) || sp.e_max <= sp.e_min) {
      throw InputError(
          fmt::format("--data: series {} has {} point(s) with v0 in [{:g}, {:g}] m/s and e in [{:g}, {:g}]; "
                      "a series needs at least 3 points whose v0 and e vary",
                      data.series[s], sp.count, sp.v0_min, sp.v0_max, sp.e_min, sp.e_max));
    }
  }
}

/// P(chi^2 >= chi2) on dof degrees of freedom; NaN where dof <= 0 (nothing left to test the fit
/// with: every comparison with a level is then false, so such a model is never viable and
/// raises no alarm)
double chi2_q(double chi2, int dof) { return dof > 0 ? gsl_cdf_chisq_Q(chi2, dof) : std::nan(""); }

/// The starting baseline: a scan of each baseline parameter (the closed form is cheap), the
/// offsets at 0. e(St) is flat where the spheres stick, so a local method needs this start.
std::vector<double> baseline_start(const DataSet& data, const ModelSpec& spec, const std::vector<double>& sigma) {
  std::vector<double> theta(spec.size(), 0.0);
  const std::size_t n = data.points.size();
  for (std::size_t k = 0; k < spec.baseline_count(); ++k) {
    double lo = std::log(1e4), hi = std::log(1e11);
    if (spec.baseline == Baseline::constant) {
      double h0 = std::numeric_limits<double>::infinity();
      for (std::size_t i = 0; i < n; ++i) {
        if (data.class_of[i] == k) h0 = std::min(h0, data.points[i].collision.liquid.film_thickness);
      }
      lo = std::log(1e-8);
      hi = std::log(0.9 * h0);
    }
    double best = std::numeric_limits<double>::infinity(), best_x = lo;
    for (int g = 0; g <= 40; ++g) {
      theta[k] = lo + (hi - lo) * g / 40.0;
      double chi2 = 0.0;
      for (std::size_t i = 0; i < n; ++i) {
        if (spec.baseline == Baseline::constant && data.class_of[i] != k) continue;
        const double r = (data.points[i].e - predict(data, i, spec, theta)) / sigma[i];
        chi2 += r * r;
      }
      if (chi2 < best) {
        best = chi2;
        best_x = theta[k];
      }
    }
    theta[k] = best_x;
  }
  return theta;
}

ModelSummary summarise(const Fit& fit, const DataSet& data) {
  ModelSummary m;
  m.name = fit.spec.name();
  for (std::size_t k = 0; k < fit.spec.size(); ++k) m.parameter_names.push_back(fit.spec.parameter_name(k, data));
  m.theta = fit.theta;
  m.theta_se = fit.theta_se;
  m.chi2 = fit.chi2;
  m.dof = fit.dof;
  m.gof_p = chi2_q(fit.chi2, fit.dof);
  m.gof_p_low = fit.dof > 0 ? gsl_cdf_chisq_P(fit.chi2, fit.dof) : std::nan("");
  m.e_model = fit.e_model;
  return m;
}

/// The whitened change of the model when candidate c at strength x joins the fitted baseline.
VectorXd signature(const DataSet& data, const Fit& base, const Candidate& c, double x,
                   const std::vector<double>& sigma) {
  const ModelSpec spec = with_effect(base.spec, c);
  std::vector<double> theta = base.theta;
  theta.insert(theta.begin() + static_cast<std::ptrdiff_t>(spec.strength_index()), std::log(x));
  VectorXd d = VectorXd::Zero(base.residual.size());
  for (std::size_t i = 0; i < data.points.size(); ++i) {
    d(idx(i)) = (predict(data, i, spec, theta) - base.e_model[i]) / sigma[i];
  }
  return d;
}

/// Projection off the columns of J: v - Q (Q^T v).
struct Projector {
  MatrixXd Q;
  explicit Projector(const MatrixXd& J) {
    Eigen::ColPivHouseholderQR<MatrixXd> qr(J);
    const Index rank = qr.rank();
    Q = MatrixXd(qr.householderQ()).leftCols(rank);
  }
  [[nodiscard]] VectorXd operator()(const VectorXd& v) const { return v - Q * (Q.transpose() * v); }
};

double gain(const VectorXd& r, const VectorXd& u) { return 2.0 * r.dot(u) - u.squaredNorm(); }

/// Linearised leave-one-series-out gap of the baseline plus, optionally, one of the grid's
/// signatures (the strength chosen on the training series).
double linear_cv_gap(const DataSet& data, const Fit& base, const NoiseModel& noise, const std::vector<VectorXd>& grid) {
  const std::size_t n = data.points.size();
  const ModelSpec& spec = base.spec;
  const Index rows = base.residual.size();
  double total = 0.0;
  for (std::size_t s = 0; s < data.series.size(); ++s) {
    VectorXd w = VectorXd::Ones(rows);
    std::vector<Index> held;
    for (std::size_t i = 0; i < n; ++i) {
      if (data.series_of[i] == s) {
        w(idx(i)) = 0.0;
        held.push_back(idx(i));
      }
    }
    const MatrixXd JT = w.asDiagonal() * base.jacobian;
    const auto solver = JT.completeOrthogonalDecomposition();
    double best_train = std::numeric_limits<double>::infinity();
    VectorXd best_resid;
    auto consider = [&](const VectorXd& d) {
      const VectorXd target = base.residual - d;
      const VectorXd delta = solver.solve(VectorXd(w.asDiagonal() * target));
      const VectorXd resid = target - base.jacobian * delta;
      const double train = (w.asDiagonal() * resid).squaredNorm();
      if (train < best_train) {
        best_train = train;
        best_resid = resid;
      }
    };
    consider(VectorXd::Zero(rows));
    for (const VectorXd& d : grid) consider(d);
    VectorXd r(idx(held.size()));
    for (std::size_t a = 0; a < held.size(); ++a) r(idx(a)) = best_resid(held[a]);
    const MatrixXd Sigma = predictive_covariance(base.jacobian, held, JT, spec, s, noise);
    total += r.dot(Sigma.ldlt().solve(r));
  }
  // per counted point, as the held-out gap (agreeing sticks keep a zero residual here too)
  int counted = 0;
  for (std::size_t i = 0; i < n; ++i) counted += data.points[i].e == 0.0 && base.e_model[i] == 0.0 ? 0 : 1;
  return counted > 0 ? total / static_cast<double>(counted) : 0.0;
}

/// Leave-one-series-out refits of a model from its full-data fit: the gap and its per-series
/// parts; the held-out predictions for the Gaussian-process correction.
struct CrossValidation {
  double gap = 0.0;
  int points = 0;  ///< held-out points the gap counts: all but the sticks predicted to stick
  std::vector<double> per_series;
  std::vector<HeldOut> held;
  std::vector<Fit> folds;
};

CrossValidation cross_validate(const DataSet& data, const Fit& full, const NoiseModel& noise,
                               const std::vector<double>& sigma) {
  CrossValidation cv;
  double total = 0.0;
  for (std::size_t s = 0; s < data.series.size(); ++s) {
    std::vector<bool> used(data.points.size());
    for (std::size_t i = 0; i < used.size(); ++i) used[i] = data.series_of[i] != s;
    std::vector<double> start = full.theta;
    start[full.spec.viscosity_index(s)] = 0.0;
    start[full.spec.film_index(s)] = 0.0;
    Fit fold = fit_model(data, full.spec, noise, sigma, start, used);
    HeldOut h = held_out(data, fold, noise, sigma, s);
    const double score = h.score();
    total += score;
    // a measured stick the held-out model also sticks at (a zero residual whatever the noise) is
    // no degree of freedom: counted, it would pull the gap of a model at the noise below 1
    int counted = 0;
    for (std::size_t a = 0; a < h.points.size(); ++a) {
      counted += data.points[h.points[a]].e == 0.0 && h.residual(static_cast<Eigen::Index>(a)) == 0.0 ? 0 : 1;
    }
    cv.points += counted;
    cv.per_series.push_back(counted > 0 ? score / static_cast<double>(counted) : 0.0);
    cv.held.push_back(std::move(h));
    cv.folds.push_back(std::move(fold));
  }
  cv.gap = cv.points > 0 ? total / static_cast<double>(cv.points) : 0.0;
  return cv;
}

/// Where the two models differ most, in units of one collision's sigma: each series' spheres at
/// speeds from half its lowest to twice its highest, with the viscosity and film scaled.
SeparatingMeasurement separate(const DataSet& data, const CandidateScore& a, const CandidateScore& b,
                               const ModelSpec& base) {
  SeparatingMeasurement best;
  best.first = a.id;
  best.second = b.id;
  const ModelSpec sa = with_effect(base, find_candidate(a.id)), sb = with_effect(base, find_candidate(b.id));
  for (std::size_t s = 0; s < data.series.size(); ++s) {
    const SeriesSpan sp = series_span(data, s);
    const double vlo = sp.v0_min, vhi = sp.v0_max;
    double sv = 0.0;  // the series' mean speed error
    for (std::size_t i = 0; i < data.points.size(); ++i) {
      if (data.series_of[i] != s) continue;
      const double v0s = data.points[i].v0_sigma;
      sv += std::isnan(v0s) ? data.points[i].e_sigma * data.points[i].v0 : v0s;
    }
    sv /= sp.count;
    const Case ca = point_case(data, sp.first, sa, a.theta), cb = point_case(data, sp.first, sb, b.theta);
    for (const double mu_factor : {1.0 / 3.0, 1.0, 3.0}) {
      for (const double h_factor : {0.5, 1.0, 2.0}) {
        for (int k = 0; k < 10; ++k) {
          const double v0 = 0.5 * vlo * std::pow(4.0 * vhi / vlo, k / 9.0);
          Case xa = ca, xb = cb;
          for (Case* c : {&xa, &xb}) {
            c->liquid.viscosity *= mu_factor;
            c->liquid.film_thickness *= h_factor;
            const double cap = 0.95 * c->liquid.film_thickness;
            c->model.roughness = std::min(c->model.roughness, cap);
            c->model.effects.roughness = std::min(c->model.effects.roughness, cap);
          }
          double ea = 0.0, eb = 0.0;
          try {
            validate(xa);
            validate(xb);
            ea = restitution(xa, v0);
            eb = restitution(xb, v0);
          } catch (const InputError&) {
            continue;  // a scaled film the bridge does not outlast: not a measurement to propose
          } catch (const NumericalError&) {
            continue;  // a corner the solver cannot finish within its budget: not proposed either
          }
          const double se = sv * std::sqrt(1.0 + 0.5 * (ea * ea + eb * eb)) / v0;
          const double sep = std::abs(ea - eb) / se;
          if (sep > best.separation) {
            best.separation = sep;
            best.series = data.series[s];
            best.v0 = v0;
            // the nominal values an experimenter would set; each model adds its own offsets
            best.viscosity = data.points[sp.first].collision.liquid.viscosity * mu_factor;
            best.film_thickness = data.points[sp.first].collision.liquid.film_thickness * h_factor;
            best.e_first = ea;
            best.e_second = eb;
          }
        }
      }
    }
  }
  return best;
}

/// Step 1: the baseline fit; sigmas re-evaluated once at its optimum, then fixed for every
/// model (out.sigma, out.baseline); the points near a stick marked there (spec.near_stick_sigma),
/// whose pulls are their quantile residuals under this and every later model.
Fit fit_baseline(const DataSet& data, ModelSpec& spec, const DiscrepancySettings& settings, DiscrepancyResult& out) {
  say(settings, "fitting the " + spec.name() + " baseline");
  std::vector<double> sigma = effective_sigmas(data, spec, std::vector<double>(spec.size(), 0.0));
  std::vector<double> start = baseline_start(data, spec, sigma);
  sigma = effective_sigmas(data, spec, start);
  Fit base = fit_model(data, spec, settings.noise, sigma, start);
  const std::vector<bool> near = near_stick_points(data, spec, base.theta);
  sigma = effective_sigmas(data, spec, base.theta);
  spec.near_stick_sigma.assign(near.size(), 0.0);
  for (std::size_t i = 0; i < near.size(); ++i) spec.near_stick_sigma[i] = near[i] ? sigma[i] : 0.0;
  base = fit_model(data, spec, settings.noise, sigma, base.theta);
  out.sigma = sigma;
  out.near_stick = near;
  out.baseline = summarise(base, data);
  return base;
}

/// The signatures of the screening per candidate, raw and projected, one per strength that
/// solved (a candidate whose every strength failed has none).
struct Screening {
  std::vector<std::vector<VectorXd>> projected, raw;
};

/// Step 2: every candidate at the grid of strengths, its statistic, the family-wise threshold,
/// which pass, and whether a discrepancy exists (out.candidates, threshold, max_statistic,
/// discrepancy).
Screening screen(const DataSet& data, const Fit& base, const std::vector<const Candidate*>& candidates,
                 const DiscrepancySettings& settings, DiscrepancyResult& out) {
  say(settings, fmt::format("screening {} candidates at {} strengths each", candidates.size(), settings.grid));
  const Projector P(base.jacobian);
  const VectorXd r = P(base.residual);
  std::vector<VectorXd> all_projected;
  Screening sc{std::vector<std::vector<VectorXd>>(candidates.size()),
               std::vector<std::vector<VectorXd>>(candidates.size())};
  for (std::size_t k = 0; k < candidates.size(); ++k) {
    const Candidate& c = *candidates[k];
    CandidateScore score;
    score.id = c.id;
    for (int g = 0; g < settings.grid; ++g) {
      const double x = c.scan_lo * std::pow(c.scan_hi / c.scan_lo, settings.grid > 1 ? g / (settings.grid - 1.0) : 0.0);
      VectorXd d;
      try {
        d = signature(data, base, c, x, out.sigma);
        if (!d.allFinite()) throw NumericalError("the model's e is not finite there");
      } catch (const NumericalError& e) {
        // an extreme of the scan the solver cannot finish (a bridge creeping apart for
        // seconds): left out of the screen and of its threshold alike
        out.notes.push_back(fmt::format("screening {} at {:g} left out: {}", c.id, x, e.what()));
        continue;
      }
      const VectorXd u = P(d);
      sc.raw[k].push_back(d);
      sc.projected[k].push_back(u);
      all_projected.push_back(u);
      const double t = gain(r, u);
      if (t > score.screen_statistic || sc.projected[k].size() == 1) {
        score.screen_statistic = std::max(0.0, t);
        score.screen_strength = x;
        score.noncentrality = u.norm();
        score.identifiability = d.norm() > 0.0 ? u.norm() / d.norm() : 0.0;
      }
    }
    out.candidates.push_back(score);
  }
  out.threshold = screen_threshold(all_projected, out.alpha_screen, settings.draws, settings.seed);
  for (CandidateScore& c : out.candidates) {
    c.passes = c.screen_statistic > out.threshold;
    out.max_statistic = std::max(out.max_statistic, c.screen_statistic);
  }
  out.discrepancy = out.max_statistic > out.threshold || out.baseline.gof_p < out.alpha_gof;
  return sc;
}

/// Step 3, the linear part: the confusion matrix, cosines between projected signatures where
/// |P d| is near 4 (a 4-sigma effect: the design's view), and the linearised leave-one-series-out
/// gaps of each candidate and of the baseline (out.confusion, cv_gap_linear, gap_before_linear).
void confusion(const DataSet& data, const Fit& base, const Screening& sc, const DiscrepancySettings& settings,
               DiscrepancyResult& out) {
  const std::size_t K = sc.projected.size();
  std::vector<VectorXd> reference(K);
  for (std::size_t k = 0; k < K; ++k) {
    const std::vector<VectorXd>& projected = sc.projected[k];
    std::size_t pick = 0;
    for (std::size_t g = 0; g < projected.size(); ++g) {
      if (std::abs(std::log(projected[g].norm() / 4.0)) < std::abs(std::log(projected[pick].norm() / 4.0))) pick = g;
    }
    reference[k] = projected.empty() ? VectorXd::Zero(base.residual.size()) : projected[pick];
  }
  out.confusion.assign(K, std::vector<double>(K, 0.0));
  for (std::size_t j = 0; j < K; ++j) {
    for (std::size_t k = 0; k < K; ++k) {
      const double den = reference[j].norm() * reference[k].norm();
      out.confusion[j][k] = den > 0.0 ? reference[j].dot(reference[k]) / den : 0.0;
    }
  }
  for (std::size_t k = 0; k < K; ++k)
    out.candidates[k].cv_gap_linear = linear_cv_gap(data, base, settings.noise, sc.raw[k]);
  out.gap_before_linear = linear_cv_gap(data, base, settings.noise, {});
}

/// Step 3, the refits, once a discrepancy exists (none on data that show none): first the
/// candidates that pass the threshold, which alone take part in the decision; the others only
/// when no passing one is viable, where their refits say whether the linearised screen missed
/// what a full refit sees (the screen-only `none` needs none of them past the threshold) and
/// what an `unexplained` report should show. The fits by candidate (empty where none was made
/// or it failed).
std::vector<std::optional<Fit>> refit_all(const DataSet& data, const ModelSpec& spec, const Fit& base,
                                          const std::vector<const Candidate*>& candidates, const Screening& sc,
                                          const DiscrepancySettings& settings, DiscrepancyResult& out,
                                          bool passing_only = false,
                                          const std::function<std::vector<double>(std::size_t)>& other_start = {}) {
  const std::size_t K = candidates.size();
  std::vector<std::optional<Fit>> refits(K);
  if (!out.discrepancy) return refits;
  auto refit = [&](std::size_t k) {
    CandidateScore& c = out.candidates[k];
    say(settings, "refitting " + spec.name() + " + " + c.id);
    const ModelSpec ks = with_effect(spec, *candidates[k]);
    if (sc.projected[k].empty()) return;  // every strength of its scan failed: nothing to start from
    std::vector<double> s0 = base.theta;
    s0.insert(s0.begin() + static_cast<std::ptrdiff_t>(ks.strength_index()), std::log(c.screen_strength));
    Fit f;
    try {
      f = fit_model(data, ks, settings.noise, out.sigma, s0);
    } catch (const NumericalError& e) {
      c.refit_error = e.what();
      out.notes.push_back("refit of " + c.id + " failed: " + c.refit_error);
      return;
    }
    // a second start where the caller has one (a pair: from the baseline, not only from the
    // first effect's own fit, whose parameters may have absorbed the second's); the lower chi2 wins
    if (const std::vector<double> s1 = other_start ? other_start(k) : std::vector<double>{}; !s1.empty()) {
      try {
        Fit g = fit_model(data, ks, settings.noise, out.sigma, s1);
        if (g.chi2 < f.chi2) f = std::move(g);
      } catch (const NumericalError&) {  // the first start's fit stands
      }
    }
    c.refitted = true;
    refits[k] = f;
    if (f.failed_trials > 0) {
      out.notes.push_back(fmt::format("refit of {}: {} trial step(s) rejected because the solve failed (last: {})",
                                      c.id, f.failed_trials, f.last_failure));
    }
    if (f.stop == FitStop::iteration_limit || f.stop == FitStop::boxed_in) {
      out.notes.push_back(
          fmt::format("refit of {} stopped: {} ({} iterations)", c.id, to_string(f.stop), f.iterations));
    }
    c.theta = f.theta;
    c.strength = std::exp(f.theta[ks.strength_index()]);
    c.strength_se = c.strength * f.theta_se[ks.strength_index()];
    c.chi2 = f.chi2;
    c.delta_chi2 = base.chi2 - f.chi2;
    const double npts = static_cast<double>(f.points);
    c.aic = f.chi2 + 2.0 * static_cast<double>(ks.global_count());
    c.bic = f.chi2 + static_cast<double>(ks.global_count()) * std::log(npts);
    c.gof_p = chi2_q(f.chi2, f.dof);
    // every strength of the model (with a second effect, the first's too): plausible and pinned down
    c.plausible = c.identified = true;
    for (std::size_t j = 0; j < ks.effects.size(); ++j) {
      const double x = std::exp(f.theta[ks.strength_index(j)]), se = x * f.theta_se[ks.strength_index(j)];
      c.plausible = c.plausible && x >= ks.effects[j]->plausible_lo && x <= ks.effects[j]->plausible_hi;
      c.identified = c.identified && std::isfinite(x) && std::isfinite(se) && se > 0.0;
    }
    // the refit must confirm the screen: its own chi2 gain past the threshold
    c.viable = c.plausible && c.identified && c.gof_p >= settings.gof_level && c.delta_chi2 > out.threshold;
    c.e_model = f.e_model;
  };
  for (std::size_t k = 0; k < K; ++k) {
    if (out.candidates[k].passes) refit(k);
  }
  const bool decided = std::any_of(out.candidates.begin(), out.candidates.end(),
                                   [](const CandidateScore& c) { return c.passes && c.viable; });
  for (std::size_t k = 0; k < K; ++k) {
    if (!out.candidates[k].passes && !decided && !passing_only) refit(k);
  }
  if (decided && !passing_only) {
    out.notes.push_back(
        "the candidates below the screen's threshold were not refitted: a passing one is viable, and only "
        "passing candidates can be named");
  }
  return refits;
}

/// Step 4: the decision among the candidates that pass, with its reasons (out.decision, effect,
/// ambiguous_set, reasons, separating). Returns the index of the named candidate, if any.
std::optional<std::size_t> decide(const DataSet& data, const ModelSpec& spec, const Fit& base,
                                  const DiscrepancySettings& settings, DiscrepancyResult& out) {
  const double gof_p = out.baseline.gof_p;
  const CandidateScore* best = nullptr;    // best refitted
  const CandidateScore* chosen = nullptr;  // best viable
  for (const CandidateScore& c : out.candidates) {
    if (!c.refitted || !c.passes) continue;
    if (!best || c.delta_chi2 > best->delta_chi2) best = &c;
    if (c.viable && (!chosen || c.delta_chi2 > chosen->delta_chi2)) chosen = &c;
  }
  auto describe = [&](const CandidateScore& c) {
    return fmt::format(
        "{}: chi2 gain {:.2f}{}, strength {}{}, goodness-of-fit p = {:.3g}", c.id, c.delta_chi2,
        c.delta_chi2 > out.threshold ? "" : " (below the threshold)",
        c.identified ? fmt::format("{:.3g} +- {:.2g}", c.strength, c.strength_se)
                     : fmt::format("{:.3g}, not identified (the refit ran away along a flat direction)", c.strength),
        c.plausible ? "" : " (implausible)", c.gof_p);
  };
  auto index_of = [&](const CandidateScore* c) { return static_cast<std::size_t>(c - out.candidates.data()); };
  if (!out.discrepancy) {
    out.decision = Decision::none;
    out.reasons.push_back(
        fmt::format("no candidate's screen statistic exceeds the family-wise threshold {:.2f} "
                    "(largest {:.2f}) and the baseline fits (chi2 = {:.1f} on {} dof, p = {:.3g})",
                    out.threshold, out.max_statistic, base.chi2, base.dof, gof_p));
  } else if (!chosen) {
    out.decision = Decision::unexplained;
    if (!best) {
      out.reasons.push_back(
          fmt::format("the baseline fails its goodness of fit (chi2 = {:.1f} on {} dof, p = {:.3g} < "
                      "{:.3g}) but no candidate's signature passes the threshold {:.2f}",
                      base.chi2, base.dof, gof_p, out.alpha_gof, out.threshold));
    } else if (gof_p >= out.alpha_gof &&
               std::all_of(out.candidates.begin(), out.candidates.end(),
                           [&](const CandidateScore& c) { return !c.passes || c.refitted; }) &&
               std::none_of(out.candidates.begin(), out.candidates.end(),
                            [&](const CandidateScore& c) { return c.refitted && c.delta_chi2 > out.threshold; })) {
      // the screen is linearised (near St_c, where e(v0) bends within a point's v0 error, it can
      // see what the model does not): a discrepancy that no refit confirms, with the baseline
      // fitting, is not one
      out.decision = Decision::none;
      out.discrepancy = false;
      out.screen_unconfirmed = true;
      out.reasons.push_back(
          fmt::format("the linearised screen passed (largest statistic {:.2f} > threshold {:.2f}) but no refit "
                      "confirms it (largest refit gain {:.2f}) and the baseline fits (chi2 = {:.1f} on {} dof, "
                      "p = {:.3g}): no discrepancy (every refit's gain is below the threshold)",
                      out.max_statistic, out.threshold, best->delta_chi2, base.chi2, base.dof, gof_p));
      for (const CandidateScore& c : out.candidates) {
        if (c.refitted && c.passes) out.reasons.push_back("not confirmed: " + describe(c));
      }
    } else {
      for (const CandidateScore& c : out.candidates) {
        if (c.refitted && c.passes) out.reasons.push_back("not viable: " + describe(c));
      }
    }
  } else if (best != chosen && best->delta_chi2 - chosen->delta_chi2 > settings.margin) {
    out.decision = Decision::unexplained;
    out.reasons.push_back("the data prefer a candidate that is not viable: " + describe(*best));
    out.reasons.push_back("the best viable one explains less: " + describe(*chosen));
  } else {
    std::vector<const CandidateScore*> rivals;
    for (const CandidateScore& c : out.candidates) {
      if (&c != chosen && c.passes && c.viable && chosen->delta_chi2 - c.delta_chi2 <= settings.margin)
        rivals.push_back(&c);
    }
    if (rivals.empty()) {
      out.decision = Decision::named;
      out.effect = chosen->id;
      out.reasons.push_back("named: " + describe(*chosen));
      for (const CandidateScore& c : out.candidates) {
        if (c.refitted && c.passes && &c != chosen) {
          // how alike the two signatures are on this design: a lead over a close look-alike is the
          // weakest kind of evidence (the study: |C| ~ 0.88 gave 2 wrong names in 20 data sets)
          const double C = std::abs(out.confusion[index_of(chosen)][index_of(&c)]);
          out.reasons.push_back(
              fmt::format("behind by {:.2f} (margin {:.1f}; |C| = {:.2f}{}): ", chosen->delta_chi2 - c.delta_chi2,
                          settings.margin, C, C > confusable_correlation ? ", confusable on this design" : "") +
              describe(c));
        }
      }
      return index_of(chosen);
    }
    out.decision = Decision::ambiguous;
    out.ambiguous_set.push_back(chosen->id);
    out.reasons.push_back("viable: " + describe(*chosen));
    for (const CandidateScore* c : rivals) {
      out.ambiguous_set.push_back(c->id);
      out.reasons.push_back(fmt::format("within {:.1f} of it: ", settings.margin) + describe(*c));
    }
    say(settings, "searching the measurement that separates " + chosen->id + " from " + rivals.front()->id);
    out.separating = separate(data, *chosen, *rivals.front(), spec);
  }
  return std::nullopt;
}

/// Step 4b: the residuals of `first` (the baseline with one effect) screened for a second
/// candidate among the others, with a family-wise threshold of its own, and the passing ones
/// refitted as pairs (out.second_look). Returns the pair's fit where one is viable and no other
/// viable pair comes within the margin; otherwise a passing screen leaves a remaining
/// discrepancy, said in the notes.
std::optional<Fit> look_for_second(const DataSet& data, const Fit& base, const Fit& first,
                                   const std::vector<const Candidate*>& candidates, const DiscrepancySettings& settings,
                                   DiscrepancyResult& out) {
  const std::string first_id = first.spec.effects.front()->id;
  std::vector<const Candidate*> rest;
  for (const Candidate* c : candidates) {
    if (c != first.spec.effects.front()) rest.push_back(c);
  }
  if (rest.empty()) return std::nullopt;
  DiscrepancyResult look;
  look.sigma = out.sigma;
  look.alpha_screen = out.alpha_screen;
  look.alpha_gof = out.alpha_gof;
  look.baseline.gof_p = 1.0;  // the second look is decided by its own screen
  say(settings, "screening the residuals of " + first.spec.name() + " for a second effect");
  const Screening sc = screen(data, first, rest, settings, look);
  // each pair also from the baseline's fit with both effects at their first screen's strengths
  auto screened_strength = [&](const std::string& id) {
    for (const CandidateScore& c : out.candidates) {
      if (c.id == id) return c.screen_strength;
    }
    return 0.0;
  };
  auto from_baseline = [&](std::size_t k) {
    std::vector<double> start = base.theta;
    const std::size_t at = base.spec.global_count();
    const double x1 = screened_strength(first_id), x2 = screened_strength(rest[k]->id);
    if (!(x1 > 0.0 && x2 > 0.0)) return std::vector<double>{};
    start.insert(start.begin() + static_cast<std::ptrdiff_t>(at), {std::log(x1), std::log(x2)});
    return start;
  };
  std::vector<std::optional<Fit>> pairs;
  if (look.discrepancy) pairs = refit_all(data, first.spec, first, rest, sc, settings, look, true, from_baseline);
  for (const std::string& note : look.notes) out.notes.push_back("second look after " + first_id + ": " + note);
  out.second_look = DiscrepancyResult::SecondLook{first_id, look.threshold, look.max_statistic, look.candidates};
  if (!look.discrepancy) return std::nullopt;
  const CandidateScore* chosen = nullptr;
  for (const CandidateScore& c : look.candidates) {
    if (c.passes && c.viable && (!chosen || c.delta_chi2 > chosen->delta_chi2)) chosen = &c;
  }
  std::string passing, rivals;
  for (const CandidateScore& c : look.candidates) {
    if (!c.passes) continue;
    passing += (passing.empty() ? "" : ", ") + c.id;
    if (chosen && &c != chosen && c.viable && chosen->delta_chi2 - c.delta_chi2 <= settings.margin) {
      rivals += (rivals.empty() ? "" : ", ") + c.id;
    }
  }
  if (chosen && rivals.empty()) {
    const std::size_t k = static_cast<std::size_t>(chosen - look.candidates.data());
    out.effects.push_back(chosen->id);
    out.reasons.push_back(fmt::format(
        "and a second effect in the residuals of {}: {} (screen statistic {:.2f} > its threshold {:.2f}; the pair's "
        "chi2 gain over {} alone {:.2f}, strength {:.3g} +- {:.2g}, goodness-of-fit p = {:.3g})",
        first.spec.name(), chosen->id, chosen->screen_statistic, look.threshold, first_id, chosen->delta_chi2,
        chosen->strength, chosen->strength_se, chosen->gof_p));
    return pairs[k];
  }
  out.remaining_discrepancy = true;
  out.notes.push_back(fmt::format(
      "a significant discrepancy remains after {}: its residuals pass the screen again for {} (largest statistic "
      "{:.2f} > threshold {:.2f}) but {}",
      first_id, passing, look.max_statistic, look.threshold,
      chosen ? fmt::format("{} and {} explain them about equally (within {:.1f} in chi2)", chosen->id, rivals,
                           settings.margin)
             : std::string("no pair's refit is viable (plausible, identified, fitting, gaining past the threshold)")));
  return std::nullopt;
}

/// Step 5: the gaps on held-out series, before (the baseline) and after (the named model), and
/// the gap with a Gaussian-process correction of the baseline (out.gap_*, final_model).
void held_out_gaps(const DataSet& data, const Fit& base, const std::optional<Fit>& named,
                   const DiscrepancySettings& settings, DiscrepancyResult& out) {
  const std::size_t n = data.points.size();
  say(settings, "leave-one-series-out refits of the baseline");
  const CrossValidation before = cross_validate(data, base, settings.noise, out.sigma);
  out.gap_before = before.gap;
  out.gap_before_series = before.per_series;
  if (data.series.size() == 1) {
    out.gap_in_sample = true;
    out.notes.push_back(
        "one series: there is no other series to hold out, so gap_before and gap_after are the full fits' "
        "whitened chi2 per point (in-sample), not predictions; give two series or more for a held-out gap");
  }
  if (!out.discrepancy) {
    // the held-out chi2 is a predictive check the detection does not use; where it fails, say so
    const int points = before.points;
    const double predictive_p = chi2_q(before.gap * points, points);
    if (predictive_p < 0.01) {
      out.notes.push_back(
          fmt::format("no discrepancy at the family-wise level, yet the baseline predicts held-out "
                      "series worse than its noise: gap {:.2f} on {} points (p = {:.2g} for a model "
                      "at the noise); an effect too weak for the screen, or one its library lacks",
                      before.gap, points, predictive_p));
    }
  }
  if (named) {
    say(settings, "leave-one-series-out refits of " + named->spec.name());
    out.final_model = summarise(*named, data);
    try {
      const CrossValidation after = cross_validate(data, *named, settings.noise, out.sigma);
      out.gap_after = after.gap;
      out.gap_after_series = after.per_series;
      // naming one effect does not explain the data where the named model still misses them
      const double after_p = chi2_q(after.gap * after.points, after.points);
      const double fit_p = chi2_q(named->chi2, named->dof);
      if (after_p < 0.01 || fit_p < settings.gof_level) {
        out.remaining_discrepancy = true;
        out.notes.push_back(fmt::format(
            "a significant discrepancy remains with {} named: held-out gap {:.2f} on {} points (p = {:.2g} for a "
            "model at the noise), chi2 = {:.1f} on {} dof (p = {:.2g}); a second effect is at work, or one outside "
            "the catalogue",
            named->spec.name(), after.gap, after.points, after_p, named->chi2, named->dof, fit_p));
      }
    } catch (const NumericalError& e) {
      out.notes.push_back("the held-out refits of " + named->spec.name() + " failed (no gap after): " + e.what());
    }
  }
  if (settings.gp_correction) {
    say(settings, "Gaussian-process correction");
    std::vector<GpFold> folds;
    for (std::size_t s = 0; s < data.series.size(); ++s) {
      GpFold f;
      f.held = before.held[s];
      for (std::size_t i = 0; i < n; ++i) {
        if (data.series_of[i] != s) {
          f.train_points.push_back(i);
          f.train_residual.push_back(before.folds[s].residual(idx(i)));
        }
      }
      folds.push_back(std::move(f));
    }
    std::vector<double> full_residual(n);
    for (std::size_t i = 0; i < n; ++i) full_residual[i] = base.residual(idx(i));
    out.gap_gp = gp_corrected_gap(data, full_residual, folds);
  }
}

}  // namespace

std::string to_string(Decision d) {
  switch (d) {
    case Decision::none: return "none";
    case Decision::named: return "named";
    case Decision::ambiguous: return "ambiguous";
    case Decision::unexplained: return "unexplained";
  }
  return "unknown";
}

bool operator==(Decision d, std::string_view word) { return to_string(d) == word; }

std::string operator+(std::string text, Decision d) { return text += to_string(d); }

std::ostream& operator<<(std::ostream& out, Decision d) { return out << to_string(d); }

double screen_threshold(const std::vector<Eigen::VectorXd>& u, double a, int draws, std::uint64_t seed) {
  if (u.empty()) return 0.0;  // no signature: no statistic can exceed 0
  if (draws < 1) throw std::invalid_argument("screen_threshold: draws must be positive");
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> gauss;
  const Index rows = u.front().size();
  MatrixXd U(rows, idx(u.size()));
  VectorXd norms(idx(u.size()));
  for (std::size_t j = 0; j < u.size(); ++j) {
    U.col(idx(j)) = u[j];
    norms(idx(j)) = u[j].squaredNorm();
  }
  std::vector<double> maxima(static_cast<std::size_t>(draws));
  VectorXd z(rows);
  for (int t = 0; t < draws; ++t) {
    for (Index k = 0; k < rows; ++k) z(k) = gauss(rng);
    // u_j are projected, so (P z)^T u_j = z^T u_j
    const VectorXd g = 2.0 * (U.transpose() * z) - norms;
    maxima[static_cast<std::size_t>(t)] = std::max(0.0, g.maxCoeff());
  }
  const auto q = static_cast<std::size_t>(std::ceil((1.0 - a) * draws)) - 1;
  std::nth_element(maxima.begin(), maxima.begin() + static_cast<std::ptrdiff_t>(q), maxima.end());
  return maxima[q];
}

DiscrepancyResult analyse(const DataSet& data, const DiscrepancySettings& settings) {
  const std::vector<const Candidate*> candidates =
      settings.candidates.empty() ? parse_candidates("all") : settings.candidates;
  ModelSpec spec = baseline_spec(settings.baseline, data);
  spec.rtol = settings.rtol;
  check_data(data, spec);
  DiscrepancyResult out;
  out.alpha_gof = settings.alpha * settings.gof_share;
  out.alpha_screen = settings.alpha - out.alpha_gof;
  for (const Measurement& m : data.points) out.St.push_back(stokes_number(m.collision, m.v0));

  const Fit base = fit_baseline(data, spec, settings, out);
  if (base.dof <= 0) {
    out.notes.push_back(fmt::format(
        "the baseline's fit cannot be tested: {} points, {} of them sticks the model also sticks at, for {} "
        "parameters (no degree of freedom left); give more points off the sticks",
        base.points, base.agreeing_sticks, base.points - base.agreeing_sticks - base.dof));
  }
  if (out.baseline.gof_p_low < out.alpha_gof) {
    out.notes.push_back(fmt::format(
        "the baseline fits better than the stated errors allow (chi2 = {:.1f} on {} dof, P(chi2 this small) = "
        "{:.2g} < {:.3g}): the errors look over-stated, which takes the screen's power to see an effect (an e "
        "measured apart from v0 read as a tracked ratio? see the e_error column and --e-error)",
        base.chi2, base.dof, out.baseline.gof_p_low, out.alpha_gof));
  }
  const Screening sc = screen(data, base, candidates, settings, out);
  confusion(data, base, sc, settings, out);
  std::vector<std::optional<Fit>> refits = refit_all(data, spec, base, candidates, sc, settings, out);
  const std::optional<std::size_t> named = decide(data, spec, base, settings, out);
  std::optional<Fit> final_fit = named ? refits[*named] : std::nullopt;
  std::optional<Fit> first = final_fit;
  if (named) {
    out.effects = {*out.effect};
  } else if (out.decision == Decision::unexplained) {
    // a passing candidate that fits plausibly and gains past the threshold but misses the data
    // (its goodness of fit fails): a second effect may be what it misses
    const CandidateScore* best = nullptr;
    for (const CandidateScore& c : out.candidates) {
      if (c.passes && c.refitted && c.plausible && c.identified && c.delta_chi2 > out.threshold &&
          (!best || c.delta_chi2 > best->delta_chi2))
        best = &c;
    }
    if (best) first = refits[static_cast<std::size_t>(best - out.candidates.data())];
  }
  if (first) {
    if (std::optional<Fit> pair = look_for_second(data, base, *first, candidates, settings, out)) {
      if (!named) {
        out.decision = Decision::named;
        out.effect = first->spec.effects.front()->id;
        out.effects.insert(out.effects.begin(), *out.effect);
        out.reasons.push_back(
            fmt::format("named: {} with a second effect, which {} alone misses", pair->spec.name(), *out.effect));
      }
      try {
        out.gap_after_first = cross_validate(data, *first, settings.noise, out.sigma).gap;
      } catch (const NumericalError& e) {
        out.notes.push_back("the held-out refits of " + first->spec.name() + " failed: " + e.what());
      }
      final_fit = pair;
    }
  }
  held_out_gaps(data, base, final_fit, settings, out);
  return out;
}

}  // namespace pendular::validation
