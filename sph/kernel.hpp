#pragma once
/// Smoothing kernels of the SPH module. The Wendland C2 kernel (Wendland 1995;
/// Dehnen & Aly 2012, Table 1) with support radius 2h:
///   W(q) = alpha_D (1 - q/2)^4 (2q + 1),  q = r/h in [0, 2],
///   alpha_2 = 7/(4 pi h^2) (planar and r-z), alpha_3 = 21/(16 pi h^3),
///   dW/dr = -5 alpha_D q (1 - q/2)^3 / h.
/// Both integrate to one over the plane or space.
#include <cmath>
#include <numbers>

namespace pendular::sph {

template <int D>
struct WendlandC2 {
  static_assert(D == 2 || D == 3, "planar/r-z (2) or 3D (3)");
  double h;  ///< smoothing length [m]

  [[nodiscard]] double support() const noexcept { return 2.0 * h; }
  [[nodiscard]] double support_squared() const noexcept { return 4.0 * h * h; }
  [[nodiscard]] double alpha() const noexcept {
    return D == 2 ? 7.0 / (4.0 * std::numbers::pi * h * h) : 21.0 / (16.0 * std::numbers::pi * h * h * h);
  }
  [[nodiscard]] double value(double r) const noexcept {
    const double q = r / h;
    if (q >= 2.0) return 0.0;
    const double t = 1.0 - 0.5 * q;
    return alpha() * t * t * t * t * (2.0 * q + 1.0);
  }
  /// dW/dr
  [[nodiscard]] double derivative(double r) const noexcept {
    const double q = r / h;
    if (q >= 2.0) return 0.0;
    const double t = 1.0 - 0.5 * q;
    return -5.0 * alpha() * q * t * t * t / h;
  }
  /// F = (dW/dr) / r, so that grad_a W_ab = F x_ab (finite at r = 0); r < 2h.
  [[nodiscard]] double gradient_factor(double r) const noexcept {
    const double t = 1.0 - 0.5 * r / h;
    return -5.0 * alpha() * t * t * t / (h * h);
  }
};

}  // namespace pendular::sph
