#include "sph/rough_pair.hpp"

#include <array>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <stdexcept>
#include <unordered_map>
#include <vector>

#include "sph/setups.hpp"

namespace pendular::sph {

AsperitySphere::AsperitySphere(double radius, double gap, int side, double asperity, double pitch, double offset)
    : radius_(radius), gap_(gap), asperity_(asperity), pitch_(pitch), offset_(offset), side_(side) {}

Vec<3> AsperitySphere::centre(double dz) const { return Vec<3>(0.0, 0.0, side_ * (gap_ + radius_) + dz); }

Vec<3> AsperitySphere::nearest_asperity(const Vec<3>& x, double dz) const {
  const double qx = offset_ + pitch_ * std::round((x[0] - offset_) / pitch_);
  const double qy = offset_ + pitch_ * std::round((x[1] - offset_) / pitch_);
  return surface_point(qx, qy, dz);
}

Vec<3> AsperitySphere::surface_point(double x, double y, double dz) const {
  const double below_centre = std::sqrt(std::max(0.0, radius_ * radius_ - x * x - y * y));
  return Vec<3>(x, y, centre(dz)[2] - side_ * below_centre);
}

std::vector<Vec<3>> AsperitySphere::asperity_centres(double reach) const {
  std::vector<Vec<3>> centres;
  if (asperity_ <= 0.0) return centres;
  const int first = static_cast<int>(std::floor((-asperity_ - offset_) / pitch_));
  const int last = static_cast<int>(std::ceil((reach - offset_) / pitch_));
  for (int i = first; i <= last; ++i) {
    for (int j = first; j <= last; ++j) {
      const double qx = offset_ + i * pitch_, qy = offset_ + j * pitch_;
      if (qx < -asperity_ || qy < -asperity_ || qx > reach || qy > reach) continue;
      centres.push_back(surface_point(qx, qy, 0.0));
    }
  }
  return centres;
}

double AsperitySphere::signed_distance(const Vec<3>& x, double dz) const {
  const double to_sphere = (x - centre(dz)).norm() - radius_;
  if (asperity_ <= 0.0) return to_sphere;
  return std::min(to_sphere, (x - nearest_asperity(x, dz)).norm() - asperity_);
}

Vec<3> AsperitySphere::normal(const Vec<3>& x, double dz) const {
  const Vec<3> from_centre = x - centre(dz);
  if (asperity_ > 0.0) {
    const Vec<3> from_asperity = x - nearest_asperity(x, dz);
    const bool at_centre = from_asperity.norm() < 1e-9 * asperity_;
    if (!at_centre && from_asperity.norm() - asperity_ < from_centre.norm() - radius_) {
      return from_asperity.normalized();
    }
  }
  return from_centre.normalized();
}

AsperitySphere upper_sphere(const RoughPairSpec& spec) {
  return {spec.radius, spec.gap, +1, spec.asperity_radius, spec.asperity_pitch, 0.0};
}

AsperitySphere lower_sphere(const RoughPairSpec& spec) {
  const double offset = spec.alignment == Alignment::interlocking ? 0.5 * spec.asperity_pitch : 0.0;
  return {spec.radius, spec.gap, -1, spec.asperity_radius, spec.asperity_pitch, offset};
}

namespace {

RigidBody<3> free_sphere(const char* name, double velocity, double mass) {
  RigidBody<3> b;
  b.name = name;
  b.mass = mass;
  b.velocity = Vec<3>(0.0, 0.0, velocity);
  b.free_axes = Vec<3>(0.0, 0.0, 1.0);  // a head-on collision
  return b;
}

/// Points kept at least `min_distance` apart, found through a hash of cells of that size.
class SparsePoints {
 public:
  explicit SparsePoints(double min_distance) : d_(min_distance) {}
  /// Keeps p unless a kept point is closer than the minimum distance; says whether it did.
  bool keep(const Vec<3>& p) {
    const std::array<long, 3> c = cell(p);
    for (long i = -1; i <= 1; ++i) {
      for (long j = -1; j <= 1; ++j) {
        for (long k = -1; k <= 1; ++k) {
          const auto it = cells_.find(key({c[0] + i, c[1] + j, c[2] + k}));
          if (it == cells_.end()) continue;
          for (const Vec<3>& q : it->second) {
            if ((q - p).squaredNorm() < d_ * d_) return false;
          }
        }
      }
    }
    cells_[key(c)].push_back(p);
    return true;
  }

 private:
  [[nodiscard]] std::array<long, 3> cell(const Vec<3>& p) const {
    return {std::lround(std::floor(p[0] / d_)), std::lround(std::floor(p[1] / d_)), std::lround(std::floor(p[2] / d_))};
  }
  static std::uint64_t key(const std::array<long, 3>& c) {
    auto part = [](long v) { return static_cast<std::uint64_t>(v + (1L << 20)) & ((1ULL << 21) - 1); };
    return part(c[0]) | (part(c[1]) << 21) | (part(c[2]) << 42);
  }
  double d_;
  std::unordered_map<std::uint64_t, std::vector<Vec<3>>> cells_;
};

/// Points on a sphere of radius r about c, about one per dx^2 (a Fibonacci lattice; one point, the
/// centre, when the shell is smaller than a spacing).
std::vector<Vec<3>> shell_points(const Vec<3>& c, double r, double dx) {
  const int n = std::max(1, static_cast<int>(std::lround(4.0 * std::numbers::pi * r * r / (dx * dx))));
  if (n == 1) return {c};
  std::vector<Vec<3>> points;
  points.reserve(static_cast<std::size_t>(n));
  const double golden = std::numbers::pi * (3.0 - std::sqrt(5.0));
  for (int k = 0; k < n; ++k) {
    const double z = 1.0 - (2.0 * k + 1.0) / n, ring = std::sqrt(1.0 - z * z), phi = golden * k;
    points.emplace_back(c + r * Vec<3>(ring * std::cos(phi), ring * std::sin(phi), z));
  }
  return points;
}

/// The boundary particles of `sphere` (body `body`) in the quadrant x, y > 0 out to R_d: its
/// asperities' shells, then its own layers under each lattice column (see rough_sphere_pair_3d).
void add_sphere_walls(System<3>& s, const AsperitySphere& sphere, int body, const RoughPairSpec& spec) {
  const double dx = spec.numerics.spacing, Rd = spec.domain_radius;
  const int layers = wall_layers(spec.numerics);
  const double depth_max = layers * dx, cell = dx * dx * dx;
  std::vector<Vec<3>> candidates;
  for (const Vec<3>& a : sphere.asperity_centres(Rd + spec.asperity_radius)) {
    for (int k = 0; k < layers; ++k) {
      const double rk = spec.asperity_radius - (k + 0.5) * dx;
      if (rk <= -0.5 * dx) break;
      for (const Vec<3>& p : shell_points(a, std::max(rk, 0.0), dx)) candidates.push_back(p);
    }
  }
  const Vec<3> c = sphere.centre(0.0);
  const int n_xy = static_cast<int>(std::ceil(Rd / dx));
  for (int i = 0; i < n_xy; ++i) {
    for (int j = 0; j < n_xy; ++j) {
      const double x = (i + 0.5) * dx, y = (j + 0.5) * dx;
      if (std::hypot(x, y) > Rd) continue;
      const Vec<3> radial = (sphere.surface_point(x, y, 0.0) - c).normalized();
      for (int k = 0; k < layers; ++k) candidates.push_back(c + (sphere.radius() - (k + 0.5) * dx) * radial);
    }
  }
  SparsePoints kept(0.6 * dx);
  for (const Vec<3>& p : candidates) {
    if (!(p[0] > 0.0 && p[1] > 0.0 && std::hypot(p[0], p[1]) <= Rd)) continue;
    const double depth = -sphere.signed_distance(p, 0.0);
    if (depth < 0.25 * dx || depth > depth_max) continue;
    if (kept.keep(p)) s.add_wall(p, cell, body, sphere.normal(p, 0.0), depth);
  }
}

}  // namespace

System<3> rough_sphere_pair_3d(const RoughPairSpec& spec) {
  const double R = spec.radius, Rd = spec.domain_radius, dx = spec.numerics.spacing;
  if (!(R > 0.0 && spec.gap > 0.0 && Rd > 0.0 && Rd < R && dx > 0.0 && spec.mass > 0.0 && spec.speed > 0.0)) {
    throw std::invalid_argument(
        "rough_sphere_pair_3d: radius, gap, spacing, mass, speed > 0 and 0 < domain_radius < radius");
  }
  if (!(spec.asperity_radius >= 0.0 && spec.asperity_pitch >= 2.0 * spec.asperity_radius &&
        spec.asperity_radius < spec.gap * (spec.alignment == Alignment::central ? 1.0 : 2.0))) {
    throw std::invalid_argument(
        "rough_sphere_pair_3d: asperity_pitch >= 2 asperity_radius, the tips apart at the start");
  }
  const bool central = spec.alignment == Alignment::central;
  System<3> s;
  s.geometry = Geometry::spatial;
  s.fluid = spec.fluid;
  s.numerics = spec.numerics;
  s.mirrors = {{0, 0.0, +1}, {1, 0.0, +1}};
  if (central) s.mirrors.push_back({2, 0.0, +1});
  s.bodies.push_back(free_sphere("upper sphere", -0.5 * spec.speed, spec.mass));
  if (!central) s.bodies.push_back(free_sphere("lower sphere", 0.5 * spec.speed, spec.mass));
  const AsperitySphere upper = upper_sphere(spec), lower = lower_sphere(spec);
  const int n_xy = static_cast<int>(std::ceil(Rd / dx));
  const double top = spec.gap + R - std::sqrt(R * R - Rd * Rd);  // a surface's height at the domain edge
  const int n_z = static_cast<int>(std::ceil(top / dx));
  const double cell = dx * dx * dx, clear = 0.4 * dx;
  for (int i = 0; i < n_xy; ++i) {
    for (int j = 0; j < n_xy; ++j) {
      const double x = (i + 0.5) * dx, y = (j + 0.5) * dx;
      if (std::hypot(x, y) > Rd) continue;
      for (int k = central ? 0 : -n_z; k < n_z; ++k) {
        const Vec<3> p(x, y, (k + 0.5) * dx);
        const double to_lower = central ? p[2] : lower.signed_distance(p, 0.0);  // central: the mirror
        if (upper.signed_distance(p, 0.0) >= clear && to_lower >= (central ? 0.0 : clear)) s.add_fluid(p, cell);
      }
    }
  }
  add_sphere_walls(s, upper, 0, spec);
  if (!central) add_sphere_walls(s, lower, 1, spec);
  const double limit = Rd + 3.0 * s.smoothing_length();
  // the fluid within a kernel of the pressure outlet (held at p = 0) cannot push back on a wall moving into it:
  // what a sphere overruns there leaves with the outflow
  const double rim = Rd - 2.0 * s.smoothing_length();
  s.keep_fluid = [limit, rim, upper, lower, central](const Vec<3>& x, const std::vector<RigidBody<3>>& bodies) {
    const double r = std::hypot(x[0], x[1]);
    if (r >= limit) return false;
    if (r < rim) return true;
    return upper.signed_distance(x, bodies[0].displacement[2]) > 0.0 &&
           (central || lower.signed_distance(x, bodies[1].displacement[2]) > 0.0);
  };
  s.pressure_outlet = [Rd](const Vec<3>& x) { return std::hypot(x[0], x[1]) > Rd; };
  return s;
}

}  // namespace pendular::sph
