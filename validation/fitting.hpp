#pragma once
/// Fitting the minimum-separation parameter to measured (St, e) by GSL nonlinear least squares
/// (gsl_multifit_nlinear, trust region with Levenberg-Marquardt steps).
#include <string>
#include <vector>

#include "validation/measured_data.hpp"

namespace pendular::validation {

enum class FitParameter { glass_transition_pressure, roughness };
FitParameter parse_fit_parameter(const std::string& name);
std::string to_string(FitParameter p);

struct FitResult {
  FitParameter param;
  std::string series;         ///< "all", or the series of a per-series fit
  double value = 0.0;         ///< P_gt [Pa] or the constant h_min [m]
  double stderr_value = 0.0;  ///< standard error from the covariance
  double chi2 = 0.0;
  int dof = 0;            ///< points - 1
  double chi2_dof = 0.0;  ///< NaN when dof = 0
  bool weighted = true;   ///< false if some point had neither e_sigma nor v0_sigma
  int iterations = 0;
  std::vector<double> St, e_measured, e_model, sigma, residual;  ///< per point; residual in sigmas
  std::vector<std::string> point_series;
};

/// The model of a point: the row's case with the glass-transition criterion at P_gt, or the
/// constant criterion at h_min, solved in closed form (exact to the reference's 1e-9).
double model_restitution(const Measurement& m, FitParameter p, double value);

/// Fits one parameter to all the points given. sigma_i^2 = e_sigma^2 + (de/dv0 v0_sigma)^2 with
/// the slope of the model, held fixed per solve and re-evaluated (three rounds); a point whose
/// only uncertainty comes through a flat e(St) gets the median sigma of the others. If no point
/// has any uncertainty the fit is unweighted and the standard error is scaled by
/// sqrt(chi2/dof) (NaN when dof = 0). Throws InputError when only some points lack
/// uncertainties or every e is 0, NumericalError if GSL fails.
FitResult fit_parameter(const std::vector<Measurement>& points, FitParameter p);

}  // namespace pendular::validation
