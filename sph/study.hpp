#pragma once
/// A study of SPH collisions over a grid of resolutions: every combination of particle spacing,
/// speed-of-sound factor and density scale run through the whole collision (sph/collision_run.hpp),
/// e extrapolated to a vanishing spacing per (C0, k) series with an uncertainty from the spread of
/// defensible fits, the reference solver on the matched models, and the pictures (e against the
/// spacing, the peak pressure against the spacing beside P_gt, pressure fields at five moments).
#include <cstddef>
#include <filesystem>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "sph/collision_plan.hpp"
#include "sph/collision_run.hpp"
#include "sph/density_scale_fit.hpp"

namespace pendular::sph {

struct StudyGrid {
  std::vector<double> spacings;        ///< [m]
  std::vector<double> c0_factors;      ///< empty: the case's [sph] c0_factor
  std::vector<double> density_scales;  ///< empty: the case's [sph] density_scale
};

/// One run of the study, as study.csv holds it.
struct StudyRow {
  double spacing = 0.0, c0_factor = 0.0, density_scale = 0.0;
  double e = 0.0;
  std::string outcome;  ///< rebound | agglomerated | failed (the message in the run's folder and study.json)
  double peak_pressure = 0.0, peak_pressure_gap = 0.0, closest_gap = 0.0;
  double particles = 0.0, steps = 0.0, wall_s = 0.0;
  std::string folder;                 ///< the run's results, relative to the study's folder
  double peak_centre_pressure = 0.0;  ///< NaN in a study written before this column
};
const io::RowSchema<StudyRow>& study_schema();

/// A fit of e against the spacing, e = e0 + a dx^p (+ b dx^2 for the quadratic), on some points.
struct ExtrapolationFit {
  std::string name;
  std::string assumption;
  std::vector<double> spacings;  ///< the points it used
  double e0 = 0.0;               ///< e at dx -> 0
  double standard_error = 0.0;   ///< of e0 from the residuals (0 for an exact fit)
  double rms_residual = 0.0;     ///< on its points
  bool all_points = false;       ///< it used every point (else the finest few: an asymptotic fit)
  bool defensible = true;        ///< see Extrapolation
  std::vector<double> coefficients;
  std::vector<double> powers;  ///< of dx, one per coefficient
  /// The fitted e at spacing dx.
  [[nodiscard]] double value_at(double dx) const;
};

/// The extrapolation of one (C0, k) series to a vanishing spacing. The fits: first order
/// e0 + a dx and second order e0 + b dx^2 on all points; with three points or more linear on the
/// finest two; with four or more linear on the finest three and the quadratic e0 + a dx + b dx^2
/// on all points. An all-points fit is defensible when its rms residual is at most twice the
/// smallest of the all-points fits that have residual freedom, or below 0.002 (the run-to-run
/// reproducibility of an SPH e, e.g. between start-up fields); the fits on the finest points are
/// asymptotic and always defensible. e0 is the first-order all-points fit's if defensible, else
/// the defensible all-points fit's with the smallest residual; sigma = max(its standard error,
/// the largest distance of a defensible fit's e0 from it).
struct Extrapolation {
  double c0_factor = 0.0, density_scale = 0.0;
  double e0 = 0.0, sigma = 0.0;
  /// e0 < 0: the spacing below which the fit's e vanishes (the SPH would agglomerate there);
  /// NaN otherwise.
  double spacing_at_zero = std::numeric_limits<double>::quiet_NaN();
  std::string headline;  ///< the fit e0 comes from
  std::vector<ExtrapolationFit> fits;
};
/// Needs two points or more with distinct spacings; throws std::invalid_argument otherwise.
Extrapolation extrapolate(const std::vector<double>& spacings, const std::vector<double>& e);

struct StudyResult {
  std::vector<StudyRow> rows;
  std::vector<Extrapolation> extrapolations;        ///< per (C0, k) series with two or more rebounds
  std::vector<DensityScaleFit> density_scale_fits;  ///< per (spacing, C0) with rebounds at two or more k
  nlohmann::json summary;                           ///< what study.json holds and `sph-study --json` prints
};

/// The plans of every run, all checked before anything is written (InputError names the key).
std::vector<SphRun> plan_study(const Case& c, double v0, const SphSettings& base, const StudyGrid& grid);

/// Progress in units of the estimated work (particles times steps), (done, total).
using StudyProgress = std::function<void(std::size_t done, std::size_t total)>;

/// A study divided across processes (the ranks of an MPI run, on a file system they share): which
/// runs are this process's and how its rows reach the root. The default is one process.
struct StudyShare {
  int rank = 0, size = 1;
  /// Every rank's bytes, in rank order, on rank 0 (an empty list elsewhere).
  std::function<std::vector<std::string>(const std::string&)> gather;
  std::function<void()> barrier;  ///< waits for every rank
};

/// The runs of each rank: the plans dealt largest estimated work first to the least loaded rank
/// (ties to the lowest), the same on every rank. owner[i] is plan i's rank.
std::vector<int> share_runs(const std::vector<SphRun>& plans, int ranks);

/// A series' compressible film: the matched reference "compressible_film" of its runs (the same
/// at every spacing of the series; its "error" if it failed), once per C0 and film stiffness in the
/// rows' order, with the density scales that share it (with mass_scaling = "stiffness" every k at
/// one C0 has the same film: it has no inertia).
struct FilmLimit {
  double c0_factor;
  std::vector<double> density_scales;
  nlohmann::json film;
  [[nodiscard]] std::string density_scale_list() const;  ///< "1, 10, 20"
};
std::vector<FilmLimit> film_limits(const std::vector<StudyRow>& rows, const nlohmann::json& reference_by_run);

/// Runs the plans coarse to fine into `folder`/runs/, writes study.csv, study.h5, study.json and the
/// plots (sph_e.png, sph_pressure.png, sph_fields.png with their gnuplot scripts). A run that fails
/// (the fluid entering a wall, a state that is not finite, memory or disk running out) is a row with outcome "failed"
/// and its message; the study goes on. Divided by `share`, each rank runs its runs (share_runs) and rank 0 writes the
/// study from every rank's rows, the same files as one process would write but for the wall times; the other ranks
/// return an empty result.
StudyResult run_study(std::vector<SphRun> plans, const std::filesystem::path& folder,
                      const StudyProgress& progress = {}, const StudyShare& share = {});

/// The analysis of a study already run into `folder` again, from its study.csv, study.json and
/// runs/ (the extrapolation, summary and plots as run_study makes them now), without rerunning;
/// a study that did not finish (no study.csv, or no study.json beside it) from the summary.json of
/// each run that did.
/// InputError names what is missing or unreadable.
StudyResult reanalyse_study(const std::filesystem::path& folder);

}  // namespace pendular::sph
