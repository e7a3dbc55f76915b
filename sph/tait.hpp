#pragma once
/// The Tait equation of state of weakly compressible SPH (seed section II.C; Monaghan 1994,
/// J. Comput. Phys. 110, 399; Batchelor's form):
///   p = B ((rho / rho0)^gamma - 1),  B = rho0 C0^2 / gamma,  gamma = 7,
/// with the local sound speed c = sqrt(dp/drho) = C0 (rho / rho0)^((gamma - 1) / 2).
/// C0 is artificial: chosen (a multiple of the largest flow speed) so that density varies by
/// about a percent, it sets the acoustic time step.
#include <cmath>

namespace pendular::sph {

struct TaitEquation {
  double rho0;                          ///< reference density [kg/m^3]
  double c0;                            ///< artificial speed of sound at rho0 [m/s]
  static constexpr double gamma = 7.0;  ///< Tait exponent [-]

  [[nodiscard]] double stiffness() const noexcept { return rho0 * c0 * c0 / gamma; }
  /// (rho / rho0)^7 by multiplications: evaluated for every particle every step.
  [[nodiscard]] double pressure(double rho) const noexcept {
    const double x = rho / rho0, x2 = x * x;
    return stiffness() * (x2 * x2 * x2 * x - 1.0);
  }
  /// The inverse; pressures at or below -B (infinite tension) map to a vanishing density floor.
  [[nodiscard]] double density(double p) const noexcept {
    const double s = 1.0 + p / stiffness();
    return rho0 * std::pow(s > 1e-6 ? s : 1e-6, 1.0 / gamma);
  }
  [[nodiscard]] double sound_speed(double rho) const noexcept { return c0 * std::pow(rho / rho0, 0.5 * (gamma - 1.0)); }
};

}  // namespace pendular::sph
