#pragma once
/// The seed's particle-tracking processing (section III.A): tracked positions of both spheres,
/// velocities from the Holoborodko smoothing differentiator (Eq. 18), the collision, the
/// pre-collision relative speed averaged over at least 50 frames, St and e with uncertainties
/// propagated from the position resolution.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "src/case.hpp"

namespace pendular::validation {

struct Track {
  std::vector<double> t;          ///< [s], equally spaced
  std::vector<double> x_striker;  ///< [m]
  std::vector<double> x_target;   ///< [m]
};

/// Reads columns `t, x_striker, x_target` (or `frame, x_striker, x_target` with fps given);
/// `#` lines are comments. Throws InputError naming what is wrong.
Track read_track(const std::string& path, std::optional<double> fps);

/// Holoborodko's smoothing differentiator of length 5 (seed Eq. 18):
/// v_i = (2 (x_{i+1} - x_{i-1}) + x_{i+2} - x_{i-2}) / (8 dt); NaN at the two frames at each end.
std::vector<double> holoborodko_velocity(const std::vector<double>& x, double dt);

struct TrackSettings {
  double sigma_x = 50e-6;  ///< position resolution, standard deviation per frame [m]
  int window = 50;         ///< frames averaged before (and after) the collision, >= 50
  int guard = 25;          ///< frames left out on each side of the collision
};

struct TrackResult {
  double v0 = 0.0, v0_sigma = 0.0;  ///< pre-collision relative speed [m/s]
  double vf = 0.0, vf_sigma = 0.0;  ///< post-collision separation speed [m/s]
  double e = 0.0, e_sigma = 0.0;
  double St = 0.0, St_sigma = 0.0;
  double t_collision = 0.0;  ///< where the pre- and post-collision lines of the relative position meet [s]
  int pre_frames = 0, post_frames = 0;
};

/// Finds the collision as the best two-line fit of the relative position, averages the
/// Holoborodko relative velocity over `window` frames on each side outside the guard band, and
/// propagates sigma_x: the mean of Eq. 18 over N consecutive frames telescopes to eight end
/// positions with squared weights summing to 40, so sigma(mean v) = sigma_x sqrt(40)/(8 dt N)
/// per sphere (times sqrt 2 for the relative speed). Throws InputError if there are too few
/// frames before or after the collision.
TrackResult analyze_track(const Track& track, const Case& c, const TrackSettings& settings);

/// A synthetic track: the trajectory of the event-aware DEM at dt = 1e-7 s (second order, |de|
/// about 1e-7 against the reference, far below tracking noise), uniform motion before and
/// after, sampled at `fps` with Gaussian position noise sigma_x from `seed`.
Track synthetic_track(const Case& c, double v0, double fps, double sigma_x, int frames_before, int frames_after,
                      std::uint64_t seed);

}  // namespace pendular::validation
