#pragma once
/// Minimum-separation kernels, seed Eq. 7: below h_min the viscous force is zero.
#include <algorithm>
#include <cmath>

namespace pendular::kernels {

/// Glass-transition gap, seed Eq. 7: h_gt = sqrt(3 mu r* |v| / P_gt), with the instantaneous
/// relative speed |v|: the gap where the central lubrication pressure 3 mu r* v / h^2 reaches
/// the glass-transition pressure P_gt.
[[nodiscard]] inline double glass_transition_gap(double viscosity, double reduced_radius, double speed,
                                                 double pressure) noexcept {
  return std::sqrt(3.0 * viscosity * reduced_radius * std::abs(speed) / pressure);
}

/// `max` criterion: h_min = max(Ra, h_gt), the larger length scale governs (seed, section V).
[[nodiscard]] inline double max_criterion_gap(double roughness, double glass_gap) noexcept {
  return std::max(roughness, glass_gap);
}

}  // namespace pendular::kernels
