#pragma once
/// Least squares of y on powers of x, y = sum_j c_j x^p_j: the fits behind the study's
/// extrapolations (to a vanishing spacing, to the real liquid's density).
#include <vector>

namespace pendular::sph {

struct PowerFit {
  std::vector<double> coefficients;  ///< c_j, one per power
  std::vector<double> powers;        ///< p_j
  /// Of c_0 (y at x = 0 when p_0 = 0), from the residuals; 0 for a fit with no residual freedom.
  double standard_error = 0.0;
  double rms_residual = 0.0;
  [[nodiscard]] double value_at(double x) const;
};

/// By column-pivoted QR (Eigen); x and y of the same length, at least as many points as powers
/// (std::invalid_argument otherwise).
PowerFit fit_powers(const std::vector<double>& x, const std::vector<double>& y, const std::vector<double>& powers);

}  // namespace pendular::sph
