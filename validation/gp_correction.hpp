#pragma once
/// How far a flexible, effect-free correction of the baseline gets (step 5 of the workflow; the
/// discrepancy term of Kennedy & O'Hagan 2001, JRSS-B 63, 425, used only as a yardstick): a Gaussian
/// process on the baseline's whitened residuals over the standardised covariates of each point
/// (ln St, ln v0, ln mu, ln h0, ln Ra, e_dry, ln r, ln E, ln rho), squared-exponential kernel,
/// unit white noise, its amplitude and length chosen on a grid by the log marginal likelihood of
/// all residuals. Each held-out series is then predicted from the other series' residuals; the
/// result is the held-out gap of baseline plus the process's prediction (its posterior covariance
/// added to the predictive covariance). It is not a floor: a physical effect can predict held-out
/// series better than a smooth correction learnt from the others (the floor is 1, the noise).
#include <vector>

#include "validation/model_fit.hpp"

namespace pendular::validation {

struct GpFold {
  HeldOut held;                           ///< the baseline's prediction of the held-out series
  std::vector<std::size_t> train_points;  ///< the points of the other series
  std::vector<double> train_residual;     ///< their whitened residuals under the fold's fit
};

/// The corrected gap; `residual` are the whitened residuals of the full-data baseline fit per point
/// (for the hyperparameters).
double gp_corrected_gap(const DataSet& data, const std::vector<double>& residual, const std::vector<GpFold>& folds);

}  // namespace pendular::validation
