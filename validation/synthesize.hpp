#pragma once
/// Synthetic measured data for the discrepancy workflow: collisions of a design (series
/// of cases, impact-speed ranges, points per series) solved by the reference solver under a
/// "truth" model (any [model] switch and [model.effects] on, at rtol 1e-12, tighter than any fit
/// uses, and a capillary bridge in Rabinovich's fuller form rather than the fits' Willett form,
/// unless the design's [truth.effects] says `capillary-form`), with the measurement's own errors:
///  - tracking noise: a position resolution sigma_x per frame at a frame rate, averaged over a
///    window of N frames by Holoborodko's differentiator, gives each relative speed the standard
///    error sqrt(2) sigma_x sqrt(40) / (8 dt N) (validation/tracking.hpp); v0 and the rebound
///    speed are drawn with it, e = vf / v0 (0 when it would be negative: a stuck pair is seen
///    at rest), e_sigma propagated; or, with noise.e_error = "independent", e measured apart
///    from v0 with its own error noise.e_sigma (a stuck pair read as 0);
///  - per-series systematic offsets: each series' true viscosity and film thickness are its
///    nominal ones times (1 + N(0, offset)); the file reports the nominal ones, as a lab would.
/// Written in the measured-data CSV (validation/measured_data.hpp), reproducible from a seed.
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "src/case.hpp"
#include "validation/measured_data.hpp"

namespace pendular::validation {

struct SeriesDesign {
  std::string name;
  Case collision;         ///< nominal case of the series (truth model switches applied)
  double v0_min, v0_max;  ///< impact speeds, log-spaced over the points [m/s]
  int points;
};

struct NoiseDesign {
  double fps = 5000.0;            ///< frame rate [1/s]
  double sigma_x = 50e-6;         ///< position resolution per frame [m]
  int window = 50;                ///< frames averaged on each side of the collision
  double viscosity_offset = 0.0;  ///< relative standard deviation of a per-series viscosity offset
  double film_offset = 0.0;       ///< relative standard deviation of a per-series film offset
  /// How e is measured: `ratio` (e = v_f / v0 from the same tracking, so e's error shares v0's)
  /// or `independent` (e measured apart, e.g. from rebound heights: e_true + N(0, e_sigma), a
  /// stuck pair read as 0); written per row in the e_error column.
  ErrorModel e_error = ErrorModel::ratio;
  double e_sigma = 0.01;  ///< standard error of an independently measured e [-]
};

struct Design {
  std::vector<SeriesDesign> series;
  NoiseDesign noise;
  std::uint64_t seed = 1;
  std::string source;  ///< the design file, for the output's header
};

/// Reads a design file (TOML; see README "Synthetic data"); throws InputError naming the key.
/// Each series' case is its preset, overlaid by the design's [truth], then by the series' own
/// `set` list, then by `sets` (the command line's `--set model.effects.id=value`).
Design read_design(const std::string& path, const std::vector<std::string>& sets = {});

/// The standard error of one relative speed from the tracking noise [m/s].
double speed_sigma(const NoiseDesign& noise);

/// Solves and perturbs every point of the design (reference solver, rtol 1e-12).
/// `progress` (optional) is called after each point with (done, total).
std::vector<Measurement> synthesize(const Design& design,
                                    const std::function<void(std::size_t, std::size_t)>& progress = {});

/// Writes the rows in the measured-data CSV (17 digits), atomically, with a header saying how
/// they were made (the design, its truth model and effects, noise, seed, versions).
void write_measurements(const std::string& path, const std::vector<Measurement>& rows, const Design& design);

}  // namespace pendular::validation
