#pragma once
/// Weighted nonlinear least squares of a ModelSpec to a DataSet (step 1 of the workflow): GSL's trust
/// region (gsl_multifit_nlinear, Levenberg-Marquardt) on the whitened residuals of the points and
/// the prior rows of the per-series offsets, with a Jacobian that knows each offset moves only
/// its own series (so a Jacobian costs (global parameters + 2) solves per point, not one per
/// column).
///
/// Noise model. A point's e = v_rebound / v0 is a ratio of two tracked speeds, so the error of
/// the residual e - f(v0) at the measured v0 has the variance
///   sigma^2 = e_sigma^2 + (f' v0_sigma)^2 + 2 f' e v0_sigma^2 / v0,
/// the last term the covariance of e's error with v0's (d e / d v0 = -e / v0 at fixed v_rebound);
/// the slope terms are taken over the point's v0 error by quadrature (speed_spread), and the
/// points near a stick are marginalised over it (near_stick_points, quantile_pull).
/// Each series s carries offsets ln(mu_s/mu) and ln(h0_s/h0) with Gaussian priors of standard
/// deviations `viscosity_offset` and `film_offset` (calibration errors of a lab's viscometer and
/// film measurement), fitted with the rest.
#include <vector>

#include <Eigen/Dense>

#include "validation/discrepancy_model.hpp"

namespace pendular::validation {

struct NoiseModel {
  double viscosity_offset = 0.03;  ///< prior standard deviation of ln(mu_s / mu) [-]
  double film_offset = 0.05;       ///< prior standard deviation of ln(h0_s / h0) [-]
};

/// sigma per point (the formula above) with f' = de/dv0 of the model at theta; a point whose
/// sigma is 0 (no e_sigma, flat e) gets the median of the others.
std::vector<double> effective_sigmas(const DataSet& data, const ModelSpec& spec, const std::vector<double>& theta);

/// The points whose pull should be marginalised over their own v0 error (quantile_pull,
/// ModelSpec::near_stick_sigma): those whose speeds within +-3 v0_sigma straddle the model's stick at theta
/// (e read 0 at one end, above it at the other). Elsewhere e(v0) is smooth over the point's
/// error and the Gaussian pull (e - f(v0)) / sigma is the quantile residual to O(f'' v0_sigma^2). A point without
/// v0_sigma is never one.
std::vector<bool> near_stick_points(const DataSet& data, const ModelSpec& spec, const std::vector<double>& theta);

/// Why a fit's iteration ended: GSL's test met; no step lowered the cost (at the optimum); the
/// last trial steps all failed to solve (boxed in, the small-step test met on rejected steps);
/// the iteration cap.
enum class FitStop { converged, no_progress, boxed_in, iteration_limit };
std::string to_string(FitStop s);

struct Fit {
  ModelSpec spec;
  std::vector<double> theta;     ///< ln parameters (layout of ModelSpec)
  std::vector<double> theta_se;  ///< standard errors from (J^T J)^-1; +inf where the data do not see it
  std::vector<double> e_model;   ///< per point, at theta
  /// Whitened residuals obs - model: the n point rows (0 for points left out), then the 2S prior
  /// rows (-offset / prior sigma).
  Eigen::VectorXd residual;
  Eigen::MatrixXd jacobian;  ///< whitened d(model)/d theta, same rows
  double chi2 = 0.0;         ///< |residual|^2
  int points = 0;            ///< points used
  /// of those, sticks the model also sticks at: measured e = 0 and model e = 0 exactly, a zero
  /// residual whatever the noise, so no degree of freedom (a censored observation)
  int agreeing_sticks = 0;
  int dof = 0;  ///< points - agreeing sticks - global parameters
  int iterations = 0;
  FitStop stop = FitStop::converged;  ///< why GSL's iteration ended
  int failed_trials = 0;              ///< trial steps rejected because their solve failed
  std::string last_failure;           ///< the solver's diagnosis of the last of them
  std::vector<bool> used;             ///< points the fit saw
};

/// Whitened Jacobian at theta over the rows of `used` points plus the prior rows.
Eigen::MatrixXd whitened_jacobian(const DataSet& data, const ModelSpec& spec, const NoiseModel& noise,
                                  const std::vector<double>& sigma, const std::vector<double>& theta,
                                  const std::vector<double>& e_at_theta, const std::vector<bool>& used);

/// Fits spec from `start` to the points marked in `used` (all if empty), sigmas held fixed.
/// A trial point whose solve fails is a rejected step (counted in failed_trials); throws
/// NumericalError with the solver's or GSL's diagnosis if the start point's solve or GSL fails.
Fit fit_model(const DataSet& data, const ModelSpec& spec, const NoiseModel& noise, const std::vector<double>& sigma,
              std::vector<double> start, std::vector<bool> used = {});

/// The predictive covariance of a held-out series' whitened residuals from the Jacobian J of a
/// fit (rows of any points): I + J_o diag(viscosity_offset^2, film_offset^2) J_o^T + J_g C J_g^T,
/// J_o the columns of the series' two offsets, J_g those of the global parameters, C their
/// covariance from the fit (`fit_jacobian`, the rows it saw).
Eigen::MatrixXd predictive_covariance(const Eigen::MatrixXd& J, const std::vector<Eigen::Index>& rows,
                                      const Eigen::MatrixXd& fit_jacobian, const ModelSpec& spec, std::size_t series,
                                      const NoiseModel& noise);

/// The prediction of series s by a fit that did not see it: its whitened residuals r (the
/// series' offsets at their prior mean, 0) and their predictive covariance Sigma = I + the
/// offsets' priors + the fit's covariance of the global parameters, through the Jacobian at the
/// fit. r^T Sigma^-1 r summed over series and divided by the points is the gap G (1 when model
/// and noise model are right).
struct HeldOut {
  std::vector<std::size_t> points;
  Eigen::VectorXd residual;
  Eigen::MatrixXd covariance;
  [[nodiscard]] double score() const { return residual.dot(covariance.ldlt().solve(residual)); }
};
HeldOut held_out(const DataSet& data, const Fit& fit, const NoiseModel& noise, const std::vector<double>& sigma,
                 std::size_t series);

}  // namespace pendular::validation
