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
class WendlandC2 {
 public:
  static_assert(D == 2 || D == 3, "planar/r-z (2) or 3D (3)");
  /// The kernel of smoothing length h [m]; its constants are computed once here, so that the
  /// pair loops multiply instead of divide.
  explicit WendlandC2(double h_)
      : h(h_),
        inverse_h_(1.0 / h_),
        alpha_(D == 2 ? 7.0 / (4.0 * std::numbers::pi * h_ * h_) : 21.0 / (16.0 * std::numbers::pi * h_ * h_ * h_)),
        gradient_coefficient_(-5.0 * alpha_ / (h_ * h_)) {}

  const double h;  ///< smoothing length [m]

  [[nodiscard]] double support() const noexcept { return 2.0 * h; }
  [[nodiscard]] double support_squared() const noexcept { return 4.0 * h * h; }
  [[nodiscard]] double alpha() const noexcept { return alpha_; }
  [[nodiscard]] double value(double r) const noexcept {
    const double q = r * inverse_h_;
    if (q >= 2.0) return 0.0;
    const double t = 1.0 - 0.5 * q;
    return alpha_ * t * t * t * t * (2.0 * q + 1.0);
  }
  /// dW/dr
  [[nodiscard]] double derivative(double r) const noexcept {
    const double q = r * inverse_h_;
    if (q >= 2.0) return 0.0;
    const double t = 1.0 - 0.5 * q;
    return -5.0 * alpha_ * q * t * t * t * inverse_h_;
  }
  /// F = (dW/dr) / r, so that grad_a W_ab = F x_ab (finite at r = 0); r < 2h.
  [[nodiscard]] double gradient_factor(double r) const noexcept {
    const double t = 1.0 - 0.5 * r * inverse_h_;
    return gradient_coefficient_ * t * t * t;
  }

 private:
  double inverse_h_, alpha_, gradient_coefficient_;
};

}  // namespace pendular::sph
