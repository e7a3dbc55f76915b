#pragma once
/// The discrepancy workflow (docs/discrepancy.md): on measured (v0, e) points, fit a baseline
/// minimum-separation model with per-series offsets, decide whether model and data disagree, score
/// every candidate effect of the catalogue, name one only when the data single it out, add it and
/// report the held-out gap before and after.
///
/// Method, in order:
///  1. baseline fit (validation/model_fit.hpp), sigmas fixed from it for every later model, so
///     chi^2 differences compare like with like;
///  2. screening: each candidate at a grid of strengths, its change of the whitened model d
///     projected off what the baseline's own parameters can absorb (P = I - Q Q^T, Q from the
///     QR of the baseline's Jacobian, Eigen); the linearised likelihood-ratio gain
///     2 r^T P d - |P d|^2, maximised over the grid, is its statistic. Its family-wise threshold
///     is the (1 - alpha_screen) quantile of the maximum over all candidates and strengths under
///     the null, r = P z with z standard normal (Monte Carlo), which accounts for the boundary at
///     strength 0, for the strengths that exist only under the alternative and for the
///     correlations between candidates. A discrepancy exists if a candidate passes it or the
///     baseline's chi^2 fails its goodness of fit at alpha_gof (alpha_screen + alpha_gof = alpha);
///  3. once a discrepancy exists the candidates that pass the threshold are refitted (strength
///     and all baseline parameters, GSL): strength with standard error, chi^2 gain, AIC, BIC,
///     goodness of fit, plausibility (only they take part in the decision); the others too when
///     no passing one is viable (a full refit can see what the linearised screen missed); every
///     candidate gets a linearised leave-one-series-out gap and its identifiability (the part of
///     its signature the baseline cannot absorb); the confusion matrix is the cosine between
///     projected signatures where |P d| is about 4 (an effect 4 sigma strong);
///  4. decision, among the candidates that pass: `named` when the best viable one (plausible
///     strength, residuals consistent with the noise at gof_level) beats every other viable one by `margin`
///     in chi^2 (= BIC: one parameter each); `ambiguous` when viable rivals are within the
///     margin (with the measurement that would separate them); `unexplained` when a discrepancy
///     exists but no candidate is viable or the data prefer a non-viable one; `none` otherwise;
///  4b. once an effect is named, or fits plausibly but misses the data: its residuals screened
///     again (step 2 with the named model as the baseline, over the other candidates, under a
///     family-wise threshold of its own) and the passing candidates refitted as pairs; a viable
///     pair with no viable rival within the margin is named with both strengths (the gap falls
///     in two steps), else a screen that passes leaves a remaining discrepancy, said in notes;
///  5. gaps: leave-one-series-out refits of the baseline and of the named model (the gap G is
///     the held-out whitened chi^2 per point with its predictive covariance, 1 at the noise), and
///     the gap of the baseline with a smooth, effect-free Gaussian-process correction of its
///     residuals (a yardstick: an effect whose gap is below it explains more than any smooth
///     correction does; the floor itself is 1, the noise).
#include <cstdint>
#include <functional>
#include <iosfwd>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "validation/model_fit.hpp"

namespace pendular::validation {
/// |C| above this: two candidates this design tells apart only when the effect is strong (the
/// larger study named roughness for hidden cavitation in 2 of 20 data sets at |C| = 0.88).
inline constexpr double confusable_correlation = 0.8;

/// What the workflow concludes (step 4 above).
enum class Decision { none, named, ambiguous, unexplained };
/// "none", "named", "ambiguous", "unexplained": the words of the report and its JSON.
std::string to_string(Decision d);
/// A decision against its word, so that code and tests may compare it with the report's text.
bool operator==(Decision d, std::string_view word);
/// The word appended to a text (messages such as "seed 3: named").
std::string operator+(std::string text, Decision d);
/// Writes the word (test failures print it).
std::ostream& operator<<(std::ostream& out, Decision d);

struct DiscrepancySettings {
  Baseline baseline = Baseline::glass_transition;
  std::vector<const Candidate*> candidates;  ///< empty: the whole catalogue
  NoiseModel noise;
  double alpha = 0.05;        ///< family-wise false-alarm rate of "a discrepancy exists"
  double gof_share = 0.2;     ///< part of alpha given to the baseline's goodness of fit
  double gof_level = 0.01;    ///< a model whose chi^2 p-value is below this does not explain the data
  double margin = 2.0;        ///< chi^2 (= BIC) lead the named candidate needs over any rival
  int grid = 9;               ///< strengths per candidate in the screening (a factor of about 2 apart)
  int draws = 20000;          ///< Monte Carlo draws for the threshold
  std::uint64_t seed = 1;     ///< of those draws
  double rtol = 1e-9;         ///< reference solver tolerance of the fits
  bool gp_correction = true;  ///< compute the gap with a Gaussian-process correction
  std::function<void(const std::string&)> progress;  ///< one line per stage, may be empty
};

struct CandidateScore {
  std::string id;
  double screen_statistic = 0.0;  ///< linearised chi^2 gain, maximised over the grid
  double screen_strength = 0.0;   ///< grid strength at that maximum
  double noncentrality = 0.0;     ///< |P d| at the screen strength (its square is the chi2 noncentrality)
  double identifiability = 0.0;   ///< |P d| / |d| there, in [0, 1]
  double cv_gap_linear = 0.0;     ///< linearised leave-one-series-out gap
  bool passes = false;            ///< screen statistic above the family-wise threshold
  bool refitted = false;
  std::string refit_error;                   ///< the solver's diagnosis when the refit failed
  double strength = 0.0, strength_se = 0.0;  ///< refit
  double chi2 = 0.0, delta_chi2 = 0.0, aic = 0.0, bic = 0.0, gof_p = 0.0;
  bool plausible = false;
  /// the refit pins the strength down: a finite, non-zero standard error (a runaway refit to an
  /// enormous strength along a flat direction reports an SE of 0, which is no error at all)
  bool identified = false;
  bool viable = false;          ///< refitted, plausible and gof_p >= gof_level
  std::vector<double> e_model;  ///< refit, per point
  std::vector<double> theta;    ///< refit parameters
};

struct SeparatingMeasurement {
  std::string series;           ///< whose spheres and film
  double v0 = 0.0;              ///< [m/s]
  double viscosity = 0.0;       ///< [Pa s], nominal (each model applies its series offset)
  double film_thickness = 0.0;  ///< [m], nominal
  std::string first, second;
  double e_first = 0.0, e_second = 0.0;
  double separation = 0.0;  ///< |e_first - e_second| / sigma_e of one such collision
};

struct ModelSummary {
  std::string name;
  std::vector<std::string> parameter_names;
  std::vector<double> theta, theta_se;
  double chi2 = 0.0;
  int dof = 0;
  double gof_p = 0.0;      ///< P(chi2 this large or larger): small when the model misses the data
  double gof_p_low = 1.0;  ///< P(chi2 this small or smaller): small when the stated errors are too large
  std::vector<double> e_model;
};

struct DiscrepancyResult {
  Decision decision = Decision::none;
  std::optional<std::string> effect;  ///< when named
  /// when named: the effect, then a second one found in its residuals (step 4b), if any
  std::vector<std::string> effects;
  std::vector<std::string> ambiguous_set;  ///< when ambiguous
  std::vector<std::string> reasons;        ///< why, one line each
  std::vector<std::string> notes;          ///< what the solver could not do (left out, failed)
  ModelSummary baseline;
  std::optional<ModelSummary> final_model;  ///< baseline + the named effect
  double threshold = 0.0;                   ///< family-wise threshold of the screen statistic
  double alpha_screen = 0.0, alpha_gof = 0.0;
  double max_statistic = 0.0;
  bool discrepancy = false;
  std::vector<CandidateScore> candidates;
  std::vector<std::vector<double>> confusion;  ///< candidates x candidates
  std::optional<SeparatingMeasurement> separating;
  double gap_before = 0.0;
  double gap_before_linear = 0.0;  ///< the baseline's gap by the screening's linearisation
  std::optional<double> gap_after;
  std::optional<double> gap_gp;  ///< baseline + Gaussian-process correction, held out (see step 5)
  bool gap_in_sample = false;    ///< one series: the gaps are in-sample, not held out
  /// the named model still misses the data: its held-out gap improbable for a model at the noise
  /// (p < 0.01), or its chi^2 failing the goodness of fit (p < gof_level)
  bool remaining_discrepancy = false;
  /// the screen passed but no refit confirmed it, so no discrepancy (decide()'s rule)
  bool screen_unconfirmed = false;
  /// Step 4b, once an effect is named (or plausibly fitted but missing the data): the named
  /// model's residuals screened for a second candidate, with its own family-wise threshold.
  struct SecondLook {
    std::string after;  ///< the effect whose residuals were screened
    double threshold = 0.0, max_statistic = 0.0;
    std::vector<CandidateScore> candidates;  ///< the other candidates, scored and refitted as pairs
  };
  std::optional<SecondLook> second_look;
  std::optional<double> gap_after_first;                    ///< with a pair named: the held-out gap of the first alone
  std::vector<double> gap_before_series, gap_after_series;  ///< per series
  std::vector<double> sigma;                                ///< per point
  std::vector<bool> near_stick;  ///< per point: its pull the quantile residual (ModelSpec::near_stick_sigma)
  std::vector<double> St;        ///< per point, nominal
};

/// The (1 - a) quantile of max(0, max_j 2 z^T u_j - |u_j|^2) over z ~ N(0, I) (the u_j already
/// projected), by `draws` Monte-Carlo draws from `seed`: the family-wise threshold of step 2.
double screen_threshold(const std::vector<Eigen::VectorXd>& u, double a, int draws, std::uint64_t seed);

/// Runs the workflow, one function per step above (fit_baseline, screen, confusion and refit_all
/// for step 3, decide, held_out_gaps). Throws InputError for data it cannot analyse (too few
/// points for the parameters, a series whose speeds or e do not vary, no uncertainties),
/// NumericalError when a solver fails.
DiscrepancyResult analyse(const DataSet& data, const DiscrepancySettings& settings);

}  // namespace pendular::validation
