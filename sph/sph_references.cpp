#include "sph/sph_references.hpp"

#include <cmath>
#include <numbers>

namespace pendular::sph {

using std::numbers::pi;

double couette_velocity(double V, double nu, double L, double y, double t) {
  double u = V * y / L;
  for (int n = 1; n <= 400; ++n) {
    const double decay = std::exp(-n * n * pi * pi * nu * t / (L * L));
    if (decay < 1e-17) break;
    u += 2.0 * V * (n % 2 ? -1.0 : 1.0) / (n * pi) * std::sin(n * pi * y / L) * decay;
  }
  return u;
}

double poiseuille_velocity(double g, double nu, double L, double y, double t) {
  double u = g * y * (L - y) / (2.0 * nu);
  for (int n = 1; n <= 801; n += 2) {
    const double decay = std::exp(-n * n * pi * pi * nu * t / (L * L));
    if (decay < 1e-17) break;
    u -= 4.0 * g * L * L / (nu * n * n * n * pi * pi * pi) * std::sin(n * pi * y / L) * decay;
  }
  return u;
}

double hagen_poiseuille_velocity(double g, double nu, double R, double r, double t) {
  double sum = 0.0;
  for (int n = 1; n <= 200; ++n) {
    // zero of J0 by Newton from McMahon's asymptotic start (d J0 / dx = -J1)
    double l = (n - 0.25) * pi + 1.0 / (8.0 * (n - 0.25) * pi);
    for (int k = 0; k < 8; ++k) l += std::cyl_bessel_j(0.0, l) / std::cyl_bessel_j(1.0, l);
    const double decay = std::exp(-l * l * nu * t / (R * R));
    if (decay < 1e-17) break;
    sum += std::cyl_bessel_j(0.0, l * r / R) / (l * l * l * std::cyl_bessel_j(1.0, l)) * decay;
  }
  return g * R * R / (4.0 * nu) * (1.0 - r * r / (R * R) - 8.0 * sum);
}

StefanCase stefan_case(int gap_over_dx, double radius_over_gap, bool planar) {
  const double dx = 1e-5, gap = gap_over_dx * dx, R = radius_over_gap * gap, V = 1e-3, rho = 1000.0;
  const double mu = rho * V * gap / 0.02;
  const double p_max = (planar ? 6.0 : 3.0) * mu * V * R * R / (gap * gap * gap);  // p at the centre
  StefanCase c;
  c.spec = DisksSpec{{rho, mu, std::sqrt(p_max / (rho * 0.005))}, {}, R, 1.03 * gap, V};
  c.spec.numerics.spacing = dx;
  c.spec.planar = planar;
  c.settle_time = 0.02 * gap / V;
  c.end_time = 0.06 * gap / V;
  return c;
}

double stefan_force(const DisksSpec& s, double t) {
  const double h = s.gap - s.speed * t;
  if (s.planar) return 4.0 * s.fluid.viscosity * s.speed * std::pow(s.radius, 3) / (h * h * h);
  return 3.0 * pi * s.fluid.viscosity * std::pow(s.radius, 4) * s.speed / (2.0 * h * h * h);
}

SphereGapCase sphere_plane_case(int gap_over_dx) {
  const double dx = 1e-5, gap = gap_over_dx * dx, V = 1e-3, rho = 1000.0;
  const double mu = rho * V * gap / 0.02, R = 100.0 * gap;
  const double p_max = 3.0 * mu * R * V / (gap * gap);
  SphereGapCase c;
  // from 1.12 gaps; measured from 1.07 (the start-up has settled) to 1.00, so h >= gap throughout
  c.spec = SphereGapSpec{{rho, mu, std::sqrt(p_max / (rho * 0.005))}, {}, R, 1.12 * gap, 19.0 * gap, V};
  c.spec.numerics.spacing = dx;
  c.settle_time = 0.05 * gap / V;
  c.end_time = 0.12 * gap / V;
  return c;
}

double truncated_force(const SphereGapSpec& s, double t) {
  const double h = s.gap - s.speed * t;
  // sphere-sphere: gap 2h, reduced radius R/2, relative speed 2V
  const double H = s.sphere_sphere ? 2.0 * h : h, r_star = s.sphere_sphere ? 0.5 * s.radius : s.radius;
  const double V = s.sphere_sphere ? 2.0 * s.speed : s.speed;
  const double h_c = H + s.domain_radius * s.domain_radius / (2.0 * r_star);
  const double cut = 1.0 - H / h_c;
  return 6.0 * pi * s.fluid.viscosity * r_star * r_star * V / H * cut * cut;
}

RoughSphereCase sphere_plane_3d_case(int gap_over_dx, bool rough) {
  const double dx = 1e-5, gap = gap_over_dx * dx, V = 1e-3, rho = 1000.0;
  const double mu = rho * V * gap / 0.02, R = 40.0 * gap;
  const double p_max = 3.0 * mu * R * V / (gap * gap);
  RoughSphereCase c;
  c.spec = RoughSphereSpec{{rho, mu, std::sqrt(p_max / (rho * 0.005))}, {}, R, 1.12 * gap, 8.0 * gap, V};
  c.spec.numerics.spacing = dx;
  if (rough) {
    c.spec.asperity_radius = 1.5 * dx;
    c.spec.asperity_pitch = 6.0 * dx;
  }
  c.same_in_rz = SphereGapSpec{c.spec.fluid, c.spec.numerics, R, c.spec.gap, c.spec.domain_radius, V};
  c.settle_time = 0.07 * gap / V;
  c.end_time = 0.10 * gap / V;
  return c;
}

FreeSphereCase free_sphere_case(int half_gap_over_dx) {
  const double h0 = 80e-6, R = 8e-3, r_star = 0.5 * R, v0 = 0.05, mu = 3.0, rho_s = 7960.0;
  const double H0 = 2.0 * h0;
  const double rho = 0.1 * mu / (v0 * H0);         // Re = rho v0 H0 / mu = 0.1 (density scaled)
  const double Rd = std::sqrt(2.0 * r_star * H0);  // the gap has doubled at the domain edge
  const double H_end = 2.0 * 5.0 / 8.0 * h0;
  const double p_max = 3.0 * mu * r_star * v0 / (H_end * H_end);
  FreeSphereCase c;
  c.approach_speed = v0;
  c.sphere_density = rho_s;
  const double mass = rho_s * 4.0 / 3.0 * pi * R * R * R;
  c.spec = SphereGapSpec{{rho, mu, std::sqrt(p_max / (rho * 0.01))}, {}, R, h0, Rd, 0.5 * v0, mass, true};
  c.spec.numerics.spacing = h0 / half_gap_over_dx;
  c.end_time = 0.9e-3;
  return c;
}

FreeSphereState free_sphere_state(const FreeSphereCase& c, const Solver<2>& s) {
  const RigidBody<2>& sphere = s.body(0);
  return {2.0 * (c.spec.gap + sphere.displacement[1]), -2.0 * sphere.velocity[1]};
}

}  // namespace pendular::sph
