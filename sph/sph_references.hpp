#pragma once
/// Analytic answers of the SPH verification ladder and the cases the tests, the
/// resolution study (bench/sph_study) and the PySPH peer share.
#include <algorithm>
#include <cmath>

#include "sph/setups.hpp"
#include "sph/solver.hpp"

namespace pendular::sph {

/// The channel and pipe cases of the ladder: nu = 1e-3 m^2/s across 1 mm, C0 set so that the
/// acoustic and viscous time steps are equal, the flow at Mach 0.1.
struct ChannelUnits {
  int across;
  double width = 1e-3, nu = 1e-3, rho = 1000.0;
  [[nodiscard]] double dx() const { return width / across; }
  [[nodiscard]] double c0() const { return 2.0 * nu / (1.3 * dx()); }
  [[nodiscard]] double u_max() const { return 0.1 * c0(); }
  [[nodiscard]] FluidProperties fluid() const { return {rho, nu * rho, c0()}; }
  [[nodiscard]] double viscous_time() const { return width * width / nu; }
};

/// Largest |u[component] - exact(x[coordinate])| / scale over the fluid particles.
template <int D, class Exact>
double max_velocity_error(const Solver<D>& s, int component, int coordinate, Exact&& exact, double scale) {
  double e = 0.0;
  for (std::size_t i = 0; i < s.fluid_count(); ++i) {
    e = std::max(e, std::abs(s.velocity(i)[component] - exact(s.position(i)[coordinate])) / scale);
  }
  return e;
}

/// Runs to `end_time`, averaging the axial fluid force on `body` over law(t) after `settle_time`.
template <class Law>
double mean_force_ratio(Solver<2>& s, std::size_t body, double settle_time, double end_time, Law&& law) {
  double sum = 0.0;
  long n = 0;
  s.advance_to(end_time, [&](const Solver<2>& sv) {
    if (sv.time() < settle_time) return;
    sum += sv.body(body).fluid_force[1] / law(sv.time());
    ++n;
  });
  return n > 0 ? sum / static_cast<double>(n) : 0.0;
}

/// Transient Couette flow, fluid at rest until the plate y = L starts at V (Morris et al. 1997):
/// u = V y / L + sum_n 2 V (-1)^n / (n pi) sin(n pi y / L) exp(-n^2 pi^2 nu t / L^2).
double couette_velocity(double V, double nu, double L, double y, double t);
/// Body-force driven Poiseuille flow from rest between plates y = 0, L:
/// u = g y (L - y) / (2 nu) - sum_{n odd} 4 g L^2 / (nu n^3 pi^3) sin(n pi y / L) exp(-n^2 pi^2 nu t / L^2).
double poiseuille_velocity(double g, double nu, double L, double y, double t);
/// Hagen-Poiseuille flow from rest in a pipe of radius R:
/// u = g R^2 / (4 nu) [1 - r^2 / R^2 - 8 sum_n J0(l_n r / R) / (l_n^3 J1(l_n)) exp(-l_n^2 nu t / R^2)],
/// l_n the zeros of J0.
double hagen_poiseuille_velocity(double g, double nu, double R, double r, double t);

/// Stefan's squeeze film between disks of radius R at gap h approaching at V (p(R) = 0):
/// F = 3 pi mu R^4 V / (2 h^3).
struct StefanCase {
  DisksSpec spec;
  double settle_time;  ///< after the start-up transient
  double end_time;     ///< the gap has closed from 1.03 to 0.97 of `gap_over_dx` spacings
};
/// Gap of `gap_over_dx` spacings, R = radius_over_gap gaps; Re = rho V h / mu = 0.02 and C0 such
/// that the largest pressure is 0.5 % of rho C0^2.
StefanCase stefan_case(int gap_over_dx, double radius_over_gap, bool planar = false);
/// Stefan's law at time t; planar plates (p = 6 mu V (L^2 - x^2) / h^3): F = 4 mu V L^3 / h^3 per
/// unit depth on the half plate.
double stefan_force(const DisksSpec& spec, double t);

/// A sphere approaching a no-slip plane at prescribed V, the domain truncated at R_d:
/// F = 6 pi mu R^2 V / h (1 - h / h_c)^2, h_c = h + R_d^2 / (2 R) (lubrication = "truncated").
struct SphereGapCase {
  SphereGapSpec spec;
  double settle_time;
  double end_time;
};
/// Gap of `gap_over_dx` spacings, R = 100 gaps (the law's own O(h / R) error, about 2 %, stays
/// small), R_d = 19 gaps (h_c = 2.8 h), Re = 0.02, 0.5 % compressibility.
SphereGapCase sphere_plane_case(int gap_over_dx);
/// The truncated lubrication force at time t of a prescribed approach (sphere-plane or sphere-sphere).
double truncated_force(const SphereGapSpec& spec, double t);

/// The 3D sphere-plane case (quarter domain), optionally with asperities on the plane: gap of
/// `gap_over_dx` spacings, R = 40 gaps, R_d = 8 gaps, Re = 0.02, 0.5 % compressibility; asperities
/// of radius 1.5 dx on a pitch of 6 dx when `rough`. The force is measured (x 4 quarters) from
/// 0.07 to 0.10 gap / V, while the gap closes from 1.05 to 1.02 gaps.
struct RoughSphereCase {
  RoughSphereSpec spec;
  SphereGapSpec same_in_rz;  ///< the smooth case in r-z (same gap history) for the truncated law
  double settle_time;
  double end_time;
};
RoughSphereCase sphere_plane_3d_case(int gap_over_dx, bool rough);

/// Two equal free spheres closing through their film (the mid-plane a mirror), no contact.
struct FreeSphereCase {
  SphereGapSpec spec;     ///< one sphere, free, at half the approach speed
  double approach_speed;  ///< v0, relative [m/s]
  double sphere_density;  ///< [kg/m^3]
  double end_time;        ///< when the half gap is about 5 / 8 of its start
};
/// Half gap h0 = 80 um of `half_gap_over_dx` spacings, R = 8 mm, R_d where the gap has doubled,
/// steel spheres at 0.05 m/s in a 3 Pa s film (St = 0.47), fluid density scaled to Re = 0.1.
FreeSphereCase free_sphere_case(int half_gap_over_dx);
struct FreeSphereState {
  double gap;             ///< between the surfaces [m]
  double approach_speed;  ///< relative [m/s]
};
FreeSphereState free_sphere_state(const FreeSphereCase& c, const Solver<2>& s);

}  // namespace pendular::sph
