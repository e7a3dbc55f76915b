#include "validation/tracking.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>

#include <fmt/format.h>

#include "dem/dem.hpp"
#include "pendular/errors.hpp"
#include "src/io/csv.hpp"
#include "src/io/parse.hpp"

namespace pendular::validation {

Track read_track(const std::string& path, std::optional<double> fps) {
  if (std::filesystem::is_directory(path)) throw InputError(fmt::format("track {}: is a directory, not a file", path));
  std::ifstream in(path);
  if (!in) throw InputError(fmt::format("track {}: cannot read the file", path));
  if (fps && !(std::isfinite(*fps) && *fps > 0.0)) {
    throw InputError(fmt::format("--fps = {} is out of range; allowed: fps > 0", *fps));
  }
  Track track;
  io::CsvReader reader(in, "track " + path);
  std::vector<std::string> header;
  while (const auto record = reader.next()) {
    const int number = record->line;
    const std::vector<std::string>& cells = record->fields;
    if (header.empty()) {
      header = cells;
      const bool by_time = header.size() == 3 && header[0] == "t";
      const bool by_frame = header.size() == 3 && header[0] == "frame";
      if (!(by_time || by_frame) || header[1] != "x_striker" || header[2] != "x_target") {
        throw InputError(
            fmt::format("track {}: header must be 't, x_striker, x_target' or 'frame, x_striker, "
                        "x_target' (line {})",
                        path, number));
      }
      if (by_frame && !fps) throw InputError(fmt::format("track {}: a frame column needs --fps", path));
      if (by_time && fps) {
        throw InputError(fmt::format(
            "--fps = {} does nothing for track {}: its first column is the time t; give --fps only with a frame "
            "column",
            *fps, path));
      }
      continue;
    }
    if (cells.size() != 3) throw InputError(fmt::format("track {} line {}: expected 3 values", path, number));
    double v[3];
    for (int i = 0; i < 3; ++i) {
      const auto x = io::parse_double(cells[i]);
      if (!x || !std::isfinite(*x)) {
        throw InputError(fmt::format("track {} line {}: {} = \"{}\" is not a number", path, number, header[i],
                                     io::excerpt(cells[i])));
      }
      v[i] = *x;
    }
    track.t.push_back(header[0] == "frame" ? v[0] / *fps : v[0]);
    track.x_striker.push_back(v[1]);
    track.x_target.push_back(v[2]);
  }
  if (track.t.size() < 10)
    throw InputError(fmt::format("track {}: {} frames; at least 10 are needed", path, track.t.size()));
  const double dt = (track.t.back() - track.t.front()) / static_cast<double>(track.t.size() - 1);
  for (std::size_t i = 1; i < track.t.size(); ++i) {
    // 1e-3 dt: times written with six significant digits still pass
    if (!(std::abs(track.t[i] - track.t[i - 1] - dt) <= 1e-3 * dt)) {
      throw InputError(fmt::format("track {}: frames are not equally spaced in time (at frame {})", path, i));
    }
  }
  return track;
}

std::vector<double> holoborodko_velocity(const std::vector<double>& x, double dt) {
  std::vector<double> v(x.size(), std::numeric_limits<double>::quiet_NaN());
  for (std::size_t i = 2; i + 2 < x.size(); ++i) {
    v[i] = (2.0 * (x[i + 1] - x[i - 1]) + x[i + 2] - x[i - 2]) / (8.0 * dt);
  }
  return v;
}

TrackResult analyze_track(const Track& track, const Case& c, const TrackSettings& s) {
  if (s.window < 50)
    throw InputError(fmt::format("--window = {} is out of range; allowed: window >= 50 frames", s.window));
  if (s.guard < 3) throw InputError(fmt::format("--guard = {} is out of range; allowed: guard >= 3 frames", s.guard));
  if (!(std::isfinite(s.sigma_x) && s.sigma_x > 0.0)) {
    throw InputError(fmt::format("--sigma-x = {} is out of range; allowed: sigma-x > 0 m", s.sigma_x));
  }
  const std::size_t n = track.t.size();
  const double dt = (track.t.back() - track.t.front()) / static_cast<double>(n - 1);
  // relative position d = x_target - x_striker: a line before and a line after the collision;
  // the breakpoint with the smallest total squared residual locates it
  std::vector<double> d(n);
  for (std::size_t i = 0; i < n; ++i) d[i] = track.x_target[i] - track.x_striker[i];
  auto line_sse = [&](std::size_t a, std::size_t b) {  // least-squares line through [a, b)
    double st = 0, sd = 0, stt = 0, std_ = 0, sdd = 0;
    const double m = static_cast<double>(b - a);
    for (std::size_t i = a; i < b; ++i) {
      st += track.t[i];
      sd += d[i];
      stt += track.t[i] * track.t[i];
      std_ += track.t[i] * d[i];
      sdd += d[i] * d[i];
    }
    const double var_t = stt - st * st / m, cov = std_ - st * sd / m, var_d = sdd - sd * sd / m;
    return std::pair{var_d - (var_t > 0 ? cov * cov / var_t : 0.0), var_t > 0 ? cov / var_t : 0.0};
  };
  std::size_t best = 0;
  double best_sse = std::numeric_limits<double>::infinity();
  for (std::size_t k = 5; k + 5 < n; ++k) {
    const double sse = line_sse(0, k).first + line_sse(k, n).first;
    if (sse < best_sse) {
      best_sse = sse;
      best = k;
    }
  }
  const int pre_end = static_cast<int>(best) - s.guard;  // exclusive
  const int pre_begin = pre_end - s.window;
  if (pre_begin < 2) {
    throw InputError(
        fmt::format("track: too few frames before the collision: {} before frame {} (t = {} s); "
                    "need {} (window {} + guard {} + 2 for Eq. 18)",
                    best, best, track.t[best], s.window + s.guard + 2, s.window, s.guard));
  }
  const int post_begin = static_cast<int>(best) + s.guard;
  const int post_end = std::min(post_begin + s.window, static_cast<int>(n) - 2);
  if (post_end - post_begin < 10) {
    throw InputError(
        fmt::format("track: too few frames after the collision: {} usable; need at least 10 beyond "
                    "the guard of {}",
                    std::max(0, post_end - post_begin), s.guard));
  }
  // Both windows must be free flight: the relative position a straight line to within the
  // noise (its variance is 2 sigma_x^2). A curved window means the guard band is too short
  // (slow exits near St_c, a liquid bridge stretching past h0): the estimate would be biased.
  auto check_free_flight = [&](int a, int b, const char* which) {
    const double sse = line_sse(static_cast<std::size_t>(a), static_cast<std::size_t>(b)).first;
    const double ratio = sse / (b - a - 2) / (2.0 * s.sigma_x * s.sigma_x);
    if (ratio > 2.0) {  // chi2/dof of ~50 frames: 1 +- 0.2, so 2 is five standard deviations
      throw InputError(
          fmt::format("track: the {} window (frames {} to {}) is not free flight: its relative position "
                      "departs from a line by {:.1f} times the noise; increase --guard (now {}) or check "
                      "--sigma-x",
                      which, a, b - 1, std::sqrt(ratio), s.guard));
    }
  };
  check_free_flight(pre_begin - 2, pre_end + 2, "pre-collision");
  check_free_flight(post_begin - 2, post_end + 2, "post-collision");
  const auto vs = holoborodko_velocity(track.x_striker, dt);
  const auto vt = holoborodko_velocity(track.x_target, dt);
  auto mean_relative = [&](int a, int b) {
    double sum = 0.0;
    for (int i = a; i < b; ++i) sum += vs[static_cast<std::size_t>(i)] - vt[static_cast<std::size_t>(i)];
    return sum / (b - a);
  };
  auto sigma_mean = [&](int frames) { return s.sigma_x * std::sqrt(80.0) / (8.0 * dt * frames); };
  TrackResult r;
  r.pre_frames = pre_end - pre_begin;
  r.post_frames = post_end - post_begin;
  r.v0 = mean_relative(pre_begin, pre_end);
  r.v0_sigma = sigma_mean(r.pre_frames);
  r.vf = -mean_relative(post_begin, post_end);
  r.vf_sigma = sigma_mean(r.post_frames);
  if (!(r.v0 > 0.0)) {
    throw InputError(
        fmt::format("track: the striker does not approach the target before the collision "
                    "(relative speed {} m/s); if the striker moves towards -x, negate the positions",
                    r.v0));
  }
  r.e = r.vf / r.v0;  // not clipped at 0: near e = 0 noise makes it negative, and clipping would bias means
  r.e_sigma = std::sqrt(std::pow(r.vf_sigma / r.v0, 2) + std::pow(r.e * r.v0_sigma / r.v0, 2));
  r.St = stokes_number(c, r.v0);
  r.St_sigma = r.St * r.v0_sigma / r.v0;
  r.t_collision = track.t[best];
  return r;
}

Track synthetic_track(const Case& c, double v0, double fps, double sigma_x, int frames_before, int frames_after,
                      std::uint64_t seed) {
  // the true trajectory: the event-aware DEM at 1e-7 s (|de| ~ 1e-7), every step recorded
  Case k = c;
  k.solver.dem = DemSettings{1e-7, 1000, DemReadout::film_exit, DemScheme::event_aware, 0.2};
  std::vector<double> ts, xs, xt;
  const Outcome o = solve_dem_observed(k, v0, [&](double t, const State& y) {
    ts.push_back(t);
    xs.push_back(y[state::x_striker]);
    xt.push_back(y[state::x_target]);
  });
  if (!o.rebound) throw InputError("synthetic track: the case does not rebound at this v0");
  const double separation0 = c.striker.radius + c.target.radius + dem_start_gap(k, v0);  // centre distance at t0
  auto position = [&](double t, bool target) {
    const auto& x = target ? xt : xs;
    if (t <= ts.front()) return (target ? separation0 : v0 * (t - ts.front())) + (target ? 0.0 : x.front());
    if (t >= ts.back()) {
      const double v = target ? o.v_target_final : o.v_striker_final;
      return (target ? separation0 : 0.0) + x.back() + v * (t - ts.back());
    }
    const auto it = std::upper_bound(ts.begin(), ts.end(), t);
    const std::size_t i = static_cast<std::size_t>(it - ts.begin()) - 1;
    const double f = (t - ts[i]) / (ts[i + 1] - ts[i]);
    return (target ? separation0 : 0.0) + x[i] + f * (x[i + 1] - x[i]);
  };
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> noise(0.0, sigma_x);
  Track track;
  const double dt = 1.0 / fps;
  const double offset = 0.37 * dt;  // film contact off the frame grid
  for (int f = -frames_before; f < frames_after; ++f) {
    const double t = f * dt + offset;
    track.t.push_back(t);
    track.x_striker.push_back(position(t, false) + noise(rng));
    track.x_target.push_back(position(t, true) + noise(rng));
  }
  return track;
}

}  // namespace pendular::validation
