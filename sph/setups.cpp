#include "sph/setups.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace pendular::sph {

int wall_layers(const Numerics& n) { return static_cast<int>(std::ceil(2.0 * n.h_ratio - 1e-9)); }

template <int D>
System<D> channel(const ChannelSpec& spec) {
  if (spec.across < 2 || spec.along < 1) throw std::invalid_argument("channel: across >= 2, along >= 1");
  System<D> s;
  s.geometry = D == 3 ? Geometry::spatial : Geometry::planar;
  s.fluid = spec.fluid;
  s.numerics = spec.numerics;
  const double dx = spec.numerics.spacing;
  const double width = spec.across * dx, length = spec.along * dx;
  s.body_acceleration[0] = spec.body_acceleration;
  s.periodic.push_back({0, 0.0, length});
  if (D == 3) s.periodic.push_back({2, 0.0, length});
  RigidBody<D> lower, upper;
  lower.name = "lower plate";
  upper.name = "upper plate";
  if (spec.upper_velocity != 0.0) {
    const double u = spec.upper_velocity;
    upper.prescribed_velocity = [u](double) {
      Vec<D> v = Vec<D>::Zero();
      v[0] = u;
      return v;
    };
  }
  s.bodies = {lower, upper};
  const int layers = wall_layers(spec.numerics);
  const double measure = std::pow(dx, D);
  const int n_third = D == 3 ? spec.along : 1;
  for (int i = 0; i < spec.along; ++i) {
    for (int k = 0; k < n_third; ++k) {
      Vec<D> p = Vec<D>::Zero();
      p[0] = (i + 0.5) * dx;
      if (D == 3) p[D - 1] = (k + 0.5) * dx;
      for (int j = 0; j < spec.across; ++j) {
        p[1] = (j + 0.5) * dx;
        s.add_fluid(p, measure);
      }
      for (int j = 0; j < layers; ++j) {
        Vec<D> up = Vec<D>::Zero();
        up[1] = 1.0;
        p[1] = -(j + 0.5) * dx;
        s.add_wall(p, measure, 0, up, (j + 0.5) * dx);
        p[1] = width + (j + 0.5) * dx;
        s.add_wall(p, measure, 1, -up, (j + 0.5) * dx);
      }
    }
  }
  return s;
}

template System<2> channel<2>(const ChannelSpec&);
template System<3> channel<3>(const ChannelSpec&);

System<2> pipe(const PipeSpec& spec) {
  if (spec.across < 2 || spec.along < 1) throw std::invalid_argument("pipe: across >= 2, along >= 1");
  System<2> s;
  s.geometry = Geometry::axisymmetric;
  s.fluid = spec.fluid;
  s.numerics = spec.numerics;
  const double dx = spec.numerics.spacing;
  const double radius = spec.across * dx;
  s.body_acceleration[1] = spec.body_acceleration;
  s.periodic.push_back({1, 0.0, spec.along * dx});
  RigidBody<2> wall;
  wall.name = "pipe wall";
  s.bodies = {wall};
  const int layers = wall_layers(spec.numerics);
  for (int k = 0; k < spec.along; ++k) {
    const double z = (k + 0.5) * dx;
    for (int i = 0; i < spec.across; ++i) s.add_fluid(Vec<2>((i + 0.5) * dx, z), dx * dx);
    for (int j = 0; j < layers; ++j)
      s.add_wall(Vec<2>(radius + (j + 0.5) * dx, z), dx * dx, 0, Vec<2>(-1.0, 0.0), (j + 0.5) * dx);
  }
  return s;
}

namespace {

RigidBody<2> moving_down(const std::string& name, double speed, double mass) {
  RigidBody<2> b;
  b.name = name;
  if (mass > 0.0) {
    b.mass = mass;
    b.velocity = Vec<2>(0.0, -speed);
  } else {
    b.prescribed_velocity = [speed](double) { return Vec<2>(0.0, -speed); };
  }
  return b;
}

}  // namespace

System<2> disks(const DisksSpec& spec) {
  if (!(spec.radius > 0.0 && spec.gap > 0.0)) throw std::invalid_argument("disks: radius and gap > 0");
  System<2> s;
  s.geometry = spec.planar ? Geometry::planar : Geometry::axisymmetric;
  if (spec.planar) s.mirrors.push_back({0, 0.0, +1});
  s.fluid = spec.fluid;
  s.numerics = spec.numerics;
  const double dx = spec.numerics.spacing;
  RigidBody<2> lower;
  lower.name = "lower disk";
  s.bodies = {lower, moving_down("upper disk", spec.speed, 0.0)};
  const int columns = static_cast<int>(std::lround(spec.radius / dx));
  const int rows = std::max(1, static_cast<int>(std::lround(spec.gap / dx)));
  const double dz = spec.gap / rows;
  const int layers = wall_layers(spec.numerics);
  for (int i = 0; i < columns; ++i) {
    const double r = (i + 0.5) * dx;
    for (int j = 0; j < rows; ++j) s.add_fluid(Vec<2>(r, (j + 0.5) * dz), dx * dz);
    for (int j = 0; j < layers; ++j) {
      s.add_wall(Vec<2>(r, -(j + 0.5) * dx), dx * dx, 0, Vec<2>(0.0, 1.0), (j + 0.5) * dx);
      s.add_wall(Vec<2>(r, spec.gap + (j + 0.5) * dx), dx * dx, 1, Vec<2>(0.0, -1.0), (j + 0.5) * dx);
    }
  }
  const double limit = spec.radius + 3.0 * s.smoothing_length();
  s.keep_fluid = [limit](const Vec<2>& x, const std::vector<RigidBody<2>>&) { return x[0] < limit; };
  return s;
}

RingedSphere::RingedSphere(const SphereGapSpec& spec)
    : radius_(spec.radius), centre_z_(spec.gap + spec.radius), ring_radius_(spec.ring_radius) {
  if (ring_radius_ <= 0.0) return;
  const double reach = spec.domain_radius + 4.0 * spec.numerics.h_ratio * spec.numerics.spacing + ring_radius_;
  for (int k = 0;; ++k) {
    const double theta = k * spec.ring_pitch / radius_;
    const Vec<2> at(radius_ * std::sin(theta), centre_z_ - radius_ * std::cos(theta));
    if (at[0] > reach || theta > 1.0) break;
    rings_.push_back(at);
  }
}

double RingedSphere::signed_distance(const Vec<2>& x, double dz, Vec<2>* normal) const {
  const Vec<2> c(0.0, centre_z_ + dz);
  double d = (x - c).norm() - radius_;
  if (normal) *normal = (x - c).normalized();
  for (const Vec<2>& ring : rings_) {
    // the ring through the point's meridian half-plane and its mirror across the axis
    for (double side : {1.0, -1.0}) {
      const Vec<2> b(side * ring[0], ring[1] + dz);
      const double di = (x - b).norm() - ring_radius_;
      if (di < d) {
        d = di;
        if (normal) *normal = (x - b).normalized();
      }
    }
  }
  return d;
}

const std::vector<Vec<2>>& RingedSphere::ring_centres() const noexcept { return rings_; }

double RingedSphere::surface_height(double r, double dz) const {
  const double R = radius_;
  double z = r < R ? centre_z_ + dz - std::sqrt(R * R - r * r) : 1e300;
  for (const Vec<2>& ring : rings_) {
    const double u = r - ring[0];
    if (std::abs(u) < ring_radius_) z = std::min(z, ring[1] + dz - std::sqrt(ring_radius_ * ring_radius_ - u * u));
  }
  return z;
}

namespace {

/// The r-z sphere with rings: fluid on a uniform lattice below the body, at least 0.4 dx from its
/// surface; boundary particles on the layers of the sphere (arcs at R - (k + 1/2) dx) and of each
/// ring section (circles at r_m - (k + 1/2) dx), one per dx of arc, kept where they lie inside the
/// union 0.25 dx to the support deep and at least 0.6 dx from a point already kept (where the
/// ring meets the sphere both layers cover the same ground). Layers along the surface, as the
/// smooth sphere's: a lattice wall's first layer lies anywhere from 0 to dx deep, and fluid met
/// it at the surface.
void add_ringed_sphere(const SphereGapSpec& spec, System<2>& s) {
  const double dx = spec.numerics.spacing, Rd = spec.domain_radius, R = spec.radius;
  const RingedSphere body(spec);
  const int layers = wall_layers(spec.numerics);
  const double depth_max = layers * dx;
  const int columns = static_cast<int>(std::lround(Rd / dx));
  const double top = body.surface_height(Rd, 0.0) + body.ring_height() + depth_max;
  const int rows = static_cast<int>(std::ceil(top / dx));
  for (int i = 0; i < columns; ++i) {
    for (int j = 0; j < rows; ++j) {
      const Vec<2> p((i + 0.5) * dx, (j + 0.5) * dx);
      // below the smooth sphere (the gap, the valleys between rings, the crevices beside them)
      const bool below = p[1] < spec.gap + R - std::sqrt(R * R - p[0] * p[0]);
      if (below && body.signed_distance(p, 0.0) >= 0.4 * dx) s.add_fluid(p, dx * dx);
    }
  }
  std::vector<Vec<2>> candidates;
  const Vec<2> centre(0.0, spec.gap + R);
  for (int k = 0; k < layers; ++k) {
    const double Rk = R - (k + 0.5) * dx;
    for (int j = 0;; ++j) {
      const double theta = (j + 0.5) * dx / Rk;
      if (Rk * std::sin(theta) > Rd) break;
      candidates.emplace_back(Rk * std::sin(theta), centre[1] - Rk * std::cos(theta));
    }
  }
  for (const Vec<2>& ring : body.ring_centres()) {
    for (int k = 0; k < layers; ++k) {
      const double rk = spec.ring_radius - (k + 0.5) * dx;
      if (rk <= 0.0) break;
      const int n = std::max(1, static_cast<int>(std::lround(2.0 * 3.141592653589793 * rk / dx)));
      for (int j = 0; j < n; ++j) {
        const double phi = 2.0 * 3.141592653589793 * (j + 0.5) / n;
        candidates.emplace_back(ring[0] + rk * std::cos(phi), ring[1] + rk * std::sin(phi));
      }
    }
  }
  std::vector<Vec<2>> kept;
  for (const Vec<2>& p : candidates) {
    if (!(p[0] > 0.0 && p[0] <= Rd)) continue;
    Vec<2> normal;
    const double depth = -body.signed_distance(p, 0.0, &normal);
    if (depth < 0.25 * dx || depth > depth_max) continue;
    const bool crowded =
        std::any_of(kept.begin(), kept.end(), [&](const Vec<2>& q) { return (q - p).squaredNorm() < 0.36 * dx * dx; });
    if (crowded) continue;
    kept.push_back(p);
    s.add_wall(p, dx * dx, 0, normal, depth);
  }
}

}  // namespace

System<2> sphere_gap(const SphereGapSpec& spec) {
  const double R = spec.radius, Rd = spec.domain_radius;
  if (!(R > 0.0 && spec.gap > 0.0 && Rd > 0.0 && Rd < R)) {
    throw std::invalid_argument("sphere_gap: radius, gap > 0 and 0 < domain_radius < radius");
  }
  const bool rings = spec.ring_radius > 0.0;
  if (rings && !(spec.ring_pitch >= 2.0 * spec.ring_radius && spec.ring_radius < spec.gap && spec.sphere_sphere)) {
    throw std::invalid_argument("sphere_gap: rings need sphere_sphere, ring_pitch >= 2 ring_radius, ring_radius < gap");
  }
  if (rings && spec.lubrication_start) {
    throw std::invalid_argument("sphere_gap: the lubrication start has no film solution over rings");
  }
  System<2> s;
  s.geometry = Geometry::axisymmetric;
  s.fluid = spec.fluid;
  s.numerics = spec.numerics;
  const double dx = spec.numerics.spacing;
  s.bodies.push_back(moving_down("sphere", spec.speed, spec.mass));
  if (spec.sphere_sphere) {
    s.mirrors.push_back({1, 0.0, +1});
  } else {
    RigidBody<2> plane;
    plane.name = "plane";
    s.bodies.push_back(plane);
  }
  const int layers = wall_layers(spec.numerics);
  const double centre = spec.gap + R;
  const int columns = static_cast<int>(std::lround(Rd / dx));
  for (int i = 0; i < columns && !rings; ++i) {
    const double r = (i + 0.5) * dx;
    const double gap = centre - std::sqrt(R * R - r * r);
    const int rows = std::max(1, static_cast<int>(std::lround(gap / dx)));
    const double dz = gap / rows;
    for (int j = 0; j < rows; ++j) s.add_fluid(Vec<2>(r, (j + 0.5) * dz), dx * dz);
    if (!spec.sphere_sphere) {
      for (int j = 0; j < layers; ++j)
        s.add_wall(Vec<2>(r, -(j + 0.5) * dx), dx * dx, 1, Vec<2>(0.0, 1.0), (j + 0.5) * dx);
    }
  }
  if (rings) add_ringed_sphere(spec, s);
  // sphere layers: arcs at R - (k + 1/2) dx, one particle per dx of arc, out to r = Rd
  for (int k = 0; k < layers && !rings; ++k) {
    const double Rk = R - (k + 0.5) * dx;
    const double dtheta = dx / Rk;
    for (int j = 0;; ++j) {
      const double theta = (j + 0.5) * dtheta;
      const double r = Rk * std::sin(theta);
      if (r > Rd) break;
      // normal: from the sphere into the fluid, i.e. away from its centre
      const Vec<2> outward(std::sin(theta), -std::cos(theta));
      s.add_wall(Vec<2>(r, centre - Rk * std::cos(theta)), dx * dx, 0, outward, (k + 0.5) * dx);
    }
  }
  const double limit = Rd + 3.0 * s.smoothing_length();
  s.keep_fluid = [limit](const Vec<2>& x, const std::vector<RigidBody<2>>&) { return x[0] < limit; };
  s.pressure_outlet = [Rd](const Vec<2>& x) { return x[0] > Rd; };
  if (spec.lubrication_start) {
    const LubricationField film(spec);
    const TaitEquation eos = s.eos();
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      if (s.body[i] >= 0) continue;
      const FilmFlow f = film.at(s.x[i][0], s.x[i][1]);
      s.v[i] = f.velocity;
      s.rho[i] = eos.density(f.pressure);
      s.mass[i] *= s.rho[i] / s.fluid.density;  // the same volume at the film's density
    }
  }
  return s;
}

namespace {
constexpr int film_grid = 4000;
}

LubricationField::LubricationField(const SphereGapSpec& spec) : spec_(spec), pressure_(film_grid + 1, 0.0) {
  const double C = (spec.sphere_sphere ? 1.5 : 6.0) * spec.fluid.viscosity * spec.speed;
  const double dr = spec.domain_radius / film_grid;
  auto slope = [&](double r) {
    const double h = gap(r);
    return C * r / (h * h * h);
  };
  for (int k = film_grid - 1; k >= 0; --k) {
    pressure_[k] = pressure_[k + 1] + 0.5 * dr * (slope(k * dr) + slope((k + 1) * dr));
  }
}

double LubricationField::gap(double r) const {
  const double R = spec_.radius;
  return spec_.gap + R - std::sqrt(R * R - r * r);
}

FilmFlow LubricationField::at(double r, double z) const {
  const double R = spec_.radius, V = spec_.speed;
  const double h = gap(r), slope = r / std::sqrt(R * R - r * r);
  const double zeta = std::clamp(z / h, 0.0, 1.0);
  Vec<2> u;
  if (spec_.sphere_sphere) {
    const double f = zeta - zeta * zeta * zeta / 3.0;
    u = Vec<2>(0.75 * r * V * (1.0 - zeta * zeta) / h,
               -0.75 * V * (2.0 * f - r * zeta * (1.0 - zeta * zeta) * slope / h));
  } else {
    const double g = 0.5 * zeta * zeta - zeta * zeta * zeta / 3.0;
    u = Vec<2>(3.0 * r * V * zeta * (1.0 - zeta) / h,
               -3.0 * V * (2.0 * g - r * zeta * zeta * (1.0 - zeta) * slope / h));
  }
  const double x = std::clamp(r / spec_.domain_radius, 0.0, 1.0) * film_grid;
  const int k = std::min(static_cast<int>(x), film_grid - 1);
  const double p = pressure_[k] + (x - k) * (pressure_[k + 1] - pressure_[k]);
  return {u, p};
}

}  // namespace pendular::sph

namespace pendular::sph {

System<3> sphere_gap_3d(const RoughSphereSpec& spec) {
  const double R = spec.radius, Rd = spec.domain_radius, dx = spec.numerics.spacing;
  if (!(R > 0.0 && spec.gap > 0.0 && Rd > 0.0 && Rd < R && dx > 0.0)) {
    throw std::invalid_argument("sphere_gap_3d: radius, gap, spacing > 0 and 0 < domain_radius < radius");
  }
  const bool rough = spec.asperity_radius > 0.0;
  if (rough && !(spec.asperity_pitch >= 2.0 * spec.asperity_radius)) {
    throw std::invalid_argument("sphere_gap_3d: asperity_pitch >= 2 asperity_radius");
  }
  System<3> s;
  s.geometry = Geometry::spatial;
  s.fluid = spec.fluid;
  s.numerics = spec.numerics;
  s.mirrors = {{0, 0.0, +1}, {1, 0.0, +1}};
  RigidBody<3> sphere, plane;
  sphere.name = "sphere";
  const double V = spec.speed;
  if (spec.mass > 0.0) {
    sphere.mass = spec.mass;
    sphere.velocity = Vec<3>(0.0, 0.0, -V);
    sphere.free_axes = Vec<3>(0.0, 0.0, 1.0);  // a head-on approach
  } else {
    sphere.prescribed_velocity = [V](double) { return Vec<3>(0.0, 0.0, -V); };
  }
  plane.name = "plane";
  s.bodies = {sphere, plane};
  const double depth_max = wall_layers(spec.numerics) * dx;
  const Vec<3> centre(0.0, 0.0, spec.gap + R);
  // the asperity nearest a point (grid of pitch p with an asperity at the origin), if any
  auto asperity_of = [&](const Vec<3>& x) {
    const double p = spec.asperity_pitch;
    return Vec<3>(p * std::round(x[0] / p), p * std::round(x[1] / p), 0.0);
  };
  const int n_xy = static_cast<int>(std::ceil(Rd / dx));
  const double top = spec.gap + R - std::sqrt(R * R - Rd * Rd);  // the gap at the domain edge
  const int n_z = static_cast<int>(std::ceil(top / dx));
  const double cell = dx * dx * dx;
  for (int i = 0; i < n_xy; ++i) {
    for (int j = 0; j < n_xy; ++j) {
      const double x = (i + 0.5) * dx, y = (j + 0.5) * dx;
      if (std::hypot(x, y) > Rd) continue;
      const int layers = static_cast<int>(std::lround(depth_max / dx));
      for (int k = -layers; k < n_z + layers; ++k) {
        const Vec<3> p(x, y, (k + 0.5) * dx);
        const Vec<3> from_centre = p - centre;
        const double to_sphere = from_centre.norm() - R;  // > 0 outside the sphere
        double to_plane = p[2];                           // > 0 above the plane (or asperity)
        Vec<3> plane_normal(0.0, 0.0, 1.0);
        if (rough) {
          const Vec<3> a = p - asperity_of(p);
          const double to_asperity = a.norm() - spec.asperity_radius;
          if (to_asperity < to_plane) {
            to_plane = to_asperity;
            plane_normal = a.normalized();
          }
        }
        if (to_sphere > 0.0 && to_plane > 0.0) {  // one lattice: fluid and walls stay dx apart
          if (p[2] < top + 0.5 * dx) s.add_fluid(p, cell);
        } else if (to_sphere < 0.0 && to_sphere > -depth_max) {
          s.add_wall(p, cell, 0, from_centre / from_centre.norm(), -to_sphere);
        } else if (to_plane <= 0.0 && to_plane > -depth_max && to_sphere > 0.0) {
          s.add_wall(p, cell, 1, plane_normal, -to_plane);
        }
      }
    }
  }
  const double limit = Rd + 3.0 * s.smoothing_length();
  s.keep_fluid = [limit](const Vec<3>& x, const std::vector<RigidBody<3>>&) { return std::hypot(x[0], x[1]) < limit; };
  s.pressure_outlet = [Rd](const Vec<3>& x) { return std::hypot(x[0], x[1]) > Rd; };
  return s;
}

}  // namespace pendular::sph
