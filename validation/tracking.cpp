#include "validation/tracking.hpp"

#include <cmath>
#include <fstream>
#include <limits>
#include <random>
#include <sstream>

#include <fmt/format.h>

#include "reference/reference_solver.hpp"
#include "src/errors.hpp"
#include "src/io/parse.hpp"

namespace pendular::validation {

Track read_track(const std::string& path, std::optional<double> fps) {
  std::ifstream in(path);
  if (!in) throw InputError(fmt::format("track {}: cannot read the file", path));
  if (fps && !(std::isfinite(*fps) && *fps > 0.0)) {
    throw InputError(fmt::format("--fps = {} is out of range; allowed: fps > 0", *fps));
  }
  Track track;
  std::string line;
  int number = 0;
  std::vector<std::string> header;
  while (std::getline(in, line)) {
    ++number;
    if (line.empty() || line[0] == '#') continue;
    std::vector<std::string> cells;
    std::stringstream ss(line);
    for (std::string cell; std::getline(ss, cell, ',');) {
      cell.erase(0, cell.find_first_not_of(" \t\r"));
      cell.erase(cell.find_last_not_of(" \t\r") + 1);
      cells.push_back(cell);
    }
    if (header.empty()) {
      header = cells;
      const bool by_time = header.size() == 3 && header[0] == "t";
      const bool by_frame = header.size() == 3 && header[0] == "frame";
      if (!(by_time || by_frame) || header[1] != "x_striker" || header[2] != "x_target") {
        throw InputError(fmt::format("track {}: header must be 't, x_striker, x_target' or 'frame, x_striker, "
                                     "x_target' (line {})", path, number));
      }
      if (by_frame && !fps) throw InputError(fmt::format("track {}: a frame column needs --fps", path));
      continue;
    }
    if (cells.size() != 3) throw InputError(fmt::format("track {} line {}: expected 3 values", path, number));
    double v[3];
    for (int i = 0; i < 3; ++i) {
      const auto x = io::parse_double(cells[i]);
      if (!x || !std::isfinite(*x)) {
        throw InputError(fmt::format("track {} line {}: {} = \"{}\" is not a number", path, number, header[i], cells[i]));
      }
      v[i] = *x;
    }
    track.t.push_back(header[0] == "frame" ? v[0] / *fps : v[0]);
    track.x_striker.push_back(v[1]);
    track.x_target.push_back(v[2]);
  }
  if (track.t.size() < 10) throw InputError(fmt::format("track {}: {} frames; at least 10 are needed", path, track.t.size()));
  const double dt = (track.t.back() - track.t.front()) / static_cast<double>(track.t.size() - 1);
  for (std::size_t i = 1; i < track.t.size(); ++i) {
    if (!(std::abs(track.t[i] - track.t[i - 1] - dt) <= 1e-6 * dt)) {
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
  if (s.window < 50) throw InputError(fmt::format("--window = {} is out of range; allowed: window >= 50 frames", s.window));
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
      st += track.t[i]; sd += d[i]; stt += track.t[i] * track.t[i]; std_ += track.t[i] * d[i]; sdd += d[i] * d[i];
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
    throw InputError(fmt::format("track: too few frames before the collision: {} before frame {} (t = {} s); "
                                 "need {} (window {} + guard {} + 2 for Eq. 18)", best, best, track.t[best],
                                 s.window + s.guard + 2, s.window, s.guard));
  }
  const int post_begin = static_cast<int>(best) + s.guard;
  const int post_end = std::min(post_begin + s.window, static_cast<int>(n) - 2);
  if (post_end - post_begin < 10) {
    throw InputError(fmt::format("track: too few frames after the collision: {} usable; need at least 10 beyond "
                                 "the guard of {}", std::max(0, post_end - post_begin), s.guard));
  }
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
  if (!(r.v0 > 0.0)) throw InputError(fmt::format("track: the spheres do not approach before the collision (v0 = {} m/s)", r.v0));
  r.e = std::max(0.0, r.vf / r.v0);
  r.e_sigma = std::sqrt(std::pow(r.vf_sigma / r.v0, 2) + std::pow(r.e * r.v0_sigma / r.v0, 2));
  r.St = stokes_number(c, r.v0);
  r.St_sigma = r.St * r.v0_sigma / r.v0;
  r.t_collision = track.t[best];
  return r;
}

Track synthetic_track(const Case& c, double v0, double fps, double sigma_x, int frames_before, int frames_after,
                      std::uint64_t seed) {
  const Outcome o = solve_reference(c, v0);
  if (!o.rebound) throw InputError("synthetic track: the case does not rebound at this v0");
  const double h0 = c.liquid.film_thickness;
  const double m_i = mass(c.striker), m_j = mass(c.target);
  const double contact_distance = c.striker.radius + c.target.radius;
  const double t_s = o.t_final;  // separation
  // at t = 0 (film contact): striker at 0 moving at v0, target at rest at r_i + r_j + h0
  const double x_t0 = contact_distance + h0;
  const double v_cm = m_i * v0 / (m_i + m_j);
  const double x_cm0 = m_j * x_t0 / (m_i + m_j);
  const double x_cm_s = x_cm0 + v_cm * t_s;
  const double xs_s = x_cm_s - m_j / (m_i + m_j) * (contact_distance + h0);
  const double xt_s = xs_s + contact_distance + h0;
  auto hermite = [](double p0, double m0, double p1, double m1, double T, double tau) {
    const double s = tau / T, s2 = s * s, s3 = s2 * s;
    return (2 * s3 - 3 * s2 + 1) * p0 + (s3 - 2 * s2 + s) * T * m0 + (-2 * s3 + 3 * s2) * p1 + (s3 - s2) * T * m1;
  };
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> noise(0.0, sigma_x);
  Track track;
  const double dt = 1.0 / fps;
  const double offset = 0.37 * dt;  // film contact off the frame grid
  for (int k = -frames_before; k < frames_after; ++k) {
    const double t = k * dt + offset;
    double xs, xt;
    if (t <= 0.0) {
      xs = v0 * t;
      xt = x_t0;
    } else if (t >= t_s) {
      xs = xs_s + o.v_striker_final * (t - t_s);
      xt = xt_s + o.v_target_final * (t - t_s);
    } else {
      xs = hermite(0.0, v0, xs_s, o.v_striker_final, t_s, t);
      xt = hermite(x_t0, 0.0, xt_s, o.v_target_final, t_s, t);
    }
    track.t.push_back(t);
    track.x_striker.push_back(xs + noise(rng));
    track.x_target.push_back(xt + noise(rng));
  }
  return track;
}

}  // namespace pendular::validation
