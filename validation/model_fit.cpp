#include "validation/model_fit.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <exception>
#include <memory>
#include <stdexcept>

#include <fmt/format.h>
#include <Eigen/Eigenvalues>
#include <gsl/gsl_blas.h>
#include <gsl/gsl_multifit_nlinear.h>

#include "pendular/errors.hpp"
#include "src/gsl_raii.hpp"

namespace pendular::validation {
namespace {

/// Forward-difference step in a ln parameter: large against the solver's 1e-9 noise in e,
/// small against the curvature of e in any parameter.
constexpr double jacobian_step = 1e-4;

std::vector<double> predict_all(const DataSet& data, const ModelSpec& spec, const std::vector<double>& theta,
                                const std::vector<bool>& used) {
  std::vector<double> e(data.points.size(), 0.0);
  for (std::size_t i = 0; i < e.size(); ++i) {
    if (used[i]) e[i] = predict(data, i, spec, theta);
  }
  return e;
}

struct Problem {
  const DataSet* data;
  const ModelSpec* spec;
  const NoiseModel* noise;
  const std::vector<double>* sigma;
  std::vector<bool> used;
  std::exception_ptr error;
  std::vector<double> last_theta, last_e;  ///< the model at the last residual evaluation
  bool started = false;                    ///< past the residual at the start point
  double last_norm = 0.0;                  ///< |f| at the last residual that was solved
  int failed_trials = 0;                   ///< trial points whose solve failed (steps rejected)
  int failed_in_a_row = 0;                 ///< of them since the last solved trial
  std::string last_failure;
};

std::vector<double> to_vector(const gsl_vector* x) {
  std::vector<double> v(x->size);
  for (std::size_t k = 0; k < x->size; ++k) v[k] = gsl_vector_get(x, k);
  return v;
}

/// GSL's f = (model - obs)/sigma on the points, offset / prior sigma on the prior rows.
void fill_residual(const Problem& p, const std::vector<double>& theta, const std::vector<double>& e, gsl_vector* f) {
  const std::size_t n = p.data->points.size();
  for (std::size_t i = 0; i < n; ++i) {
    gsl_vector_set(f, i, p.used[i] ? (e[i] - p.data->points[i].e) / (*p.sigma)[i] : 0.0);
  }
  for (std::size_t s = 0; s < p.spec->series_count; ++s) {
    gsl_vector_set(f, n + 2 * s, theta[p.spec->viscosity_index(s)] / p.noise->viscosity_offset);
    gsl_vector_set(f, n + 2 * s + 1, theta[p.spec->film_index(s)] / p.noise->film_offset);
  }
}

/// Residual entries of a trial point whose solve failed, at least this and 1e3 times the last
/// solved |f|: larger than the current cost, so the trust region rejects the step and shrinks its
/// radius (GSL's driver would otherwise stop the fit). Finite: GSL's norm of inf is NaN, and a
/// NaN comparison would accept the step.
constexpr double rejected_residual = 1e8;

int residual_callback(const gsl_vector* x, void* params, gsl_vector* f) {
  auto* p = static_cast<Problem*>(params);
  try {
    const auto theta = to_vector(x);
    std::vector<double> e;
    try {
      e = predict_all(*p->data, *p->spec, theta, p->used);
    } catch (const NumericalError& err) {
      if (!p->started) throw;  // the start point itself: nothing to fall back on
      ++p->failed_trials;
      ++p->failed_in_a_row;
      p->last_failure = err.what();
      gsl_vector_set_all(f, std::max(rejected_residual, 1e3 * p->last_norm));
      return GSL_SUCCESS;
    }
    fill_residual(*p, theta, e, f);
    p->last_theta = theta;
    p->last_e = e;
    p->last_norm = gsl_blas_dnrm2(f);
    p->failed_in_a_row = 0;
    p->started = true;
  } catch (...) {
    p->error = std::current_exception();
    return GSL_EBADFUNC;
  }
  return GSL_SUCCESS;
}

int jacobian_callback(const gsl_vector* x, void* params, gsl_matrix* J) {
  auto* p = static_cast<Problem*>(params);
  try {
    const auto theta = to_vector(x);
    const auto e = theta == p->last_theta ? p->last_e : predict_all(*p->data, *p->spec, theta, p->used);
    const Eigen::MatrixXd jac = whitened_jacobian(*p->data, *p->spec, *p->noise, *p->sigma, theta, e, p->used);
    for (Eigen::Index r = 0; r < jac.rows(); ++r) {
      for (Eigen::Index c = 0; c < jac.cols(); ++c) gsl_matrix_set(J, r, c, jac(r, c));
    }
  } catch (...) {
    p->error = std::current_exception();
    return GSL_EBADFUNC;
  }
  return GSL_SUCCESS;
}

struct WorkspaceDeleter {
  void operator()(gsl_multifit_nlinear_workspace* w) const noexcept { gsl_multifit_nlinear_free(w); }
};

}  // namespace

std::string to_string(FitStop s) {
  switch (s) {
    case FitStop::converged: return "converged";
    case FitStop::no_progress: return "no progress";
    case FitStop::boxed_in: return "no progress (the solves around the point failed)";
    case FitStop::iteration_limit: return "iteration limit";
  }
  return "unknown";
}

std::vector<double> effective_sigmas(const DataSet& data, const ModelSpec& spec, const std::vector<double>& theta) {
  std::vector<double> sigma, positive;
  for (std::size_t i = 0; i < data.points.size(); ++i) {
    const Measurement& m = data.points[i];
    const double se = std::isnan(m.e_sigma) ? 0.0 : m.e_sigma;
    double var = se * se;
    if (!std::isnan(m.v0_sigma)) {
      const SpeedSpread spread = speed_spread(point_case(data, i, spec, theta), m.v0, m.v0_sigma);
      const double independent = var + spread.variance;
      // e = v_f / v0 shares v0's error: Cov(e_measured, v0_measured) = -E[e] v0_sigma^2 / v0, the
      // covariance term (with the model's mean e: a noisy stick's measured e may be below 0),
      // which cannot make the variance vanish (floored); an e measured apart from v0 has none
      var = m.e_error == ErrorModel::ratio
                ? std::max(independent + 2.0 * spread.covariance * spread.mean / m.v0, 0.1 * independent)
                : independent;
    }
    sigma.push_back(std::sqrt(var));
    if (sigma.back() > 0.0) positive.push_back(sigma.back());
  }
  if (positive.empty()) {
    throw InputError("discrepancy: no point has an uncertainty (e_sigma or v0_sigma); the noise model needs them");
  }
  std::nth_element(positive.begin(), positive.begin() + positive.size() / 2, positive.end());
  for (double& s : sigma) {
    if (s <= 0.0) s = positive[positive.size() / 2];
  }
  return sigma;
}

/// Three standard errors: a stick further off moves a point's quantile only in the tail beyond
/// 3 (the 12-node rule's outer nodes there, at 3.2, 4.3 and 5.5, weigh 2.2e-3, 4.8e-5 and
/// 1.5e-7), where the Gaussian pull and the quantile agree to within the rule's resolution.
constexpr double near_stick_reach = 3.0;

std::vector<bool> near_stick_points(const DataSet& data, const ModelSpec& spec, const std::vector<double>& theta) {
  std::vector<bool> near(data.points.size(), false);
  for (std::size_t i = 0; i < near.size(); ++i) {
    const Measurement& m = data.points[i];
    // without e_sigma the predictive CDF is a step in every node (no error at a known speed)
    if (std::isnan(m.v0_sigma) || m.v0_sigma <= 0.0 || std::isnan(m.e_sigma) || m.e_sigma <= 0.0) continue;
    const Case c = point_case(data, i, spec, theta);
    const double reach = near_stick_reach * m.v0_sigma;
    const bool low_sticks = restitution(c, std::max(m.v0 - reach, 1e-3 * m.v0)) == 0.0;
    const bool high_sticks = restitution(c, m.v0 + reach) == 0.0;
    near[i] = low_sticks != high_sticks;
  }
  return near;
}

Eigen::MatrixXd whitened_jacobian(const DataSet& data, const ModelSpec& spec, const NoiseModel& noise,
                                  const std::vector<double>& sigma, const std::vector<double>& theta,
                                  const std::vector<double>& e_at_theta, const std::vector<bool>& used) {
  const std::size_t n = data.points.size();
  const std::size_t S = spec.series_count;
  Eigen::MatrixXd J =
      Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(n + 2 * S), static_cast<Eigen::Index>(spec.size()));
  // forward differences; a point whose solve fails a step forward (a solver's step budget met
  // at the edge of what it can finish) takes the backward difference instead
  auto column = [&](const std::vector<std::size_t>& moved, auto&& column_of_point) {
    std::vector<double> forward = theta, backward = theta;
    for (std::size_t k : moved) {
      forward[k] += jacobian_step;
      backward[k] -= jacobian_step;
    }
    for (std::size_t i = 0; i < n; ++i) {
      if (!used[i]) continue;
      double de = 0.0;
      try {
        de = predict(data, i, spec, forward) - e_at_theta[i];
      } catch (const NumericalError&) {
        de = e_at_theta[i] - predict(data, i, spec, backward);
      }
      J(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(column_of_point(i))) = de / jacobian_step / sigma[i];
    }
  };
  for (std::size_t k = 0; k < spec.global_count(); ++k) column({k}, [k](std::size_t) { return k; });
  // every series' viscosity offset at once (each moves only its own points), then the films
  for (int which = 0; which < 2; ++which) {
    std::vector<std::size_t> moved;
    for (std::size_t s = 0; s < S; ++s) moved.push_back(which == 0 ? spec.viscosity_index(s) : spec.film_index(s));
    column(moved, [&](std::size_t i) {
      const std::size_t s = data.series_of[i];
      return which == 0 ? spec.viscosity_index(s) : spec.film_index(s);
    });
  }
  for (std::size_t s = 0; s < S; ++s) {
    J(static_cast<Eigen::Index>(n + 2 * s), static_cast<Eigen::Index>(spec.viscosity_index(s))) =
        1.0 / noise.viscosity_offset;
    J(static_cast<Eigen::Index>(n + 2 * s + 1), static_cast<Eigen::Index>(spec.film_index(s))) =
        1.0 / noise.film_offset;
  }
  return J;
}

Fit fit_model(const DataSet& data, const ModelSpec& spec, const NoiseModel& noise, const std::vector<double>& sigma,
              std::vector<double> start, std::vector<bool> used) {
  const std::size_t n = data.points.size();
  if (used.empty()) used.assign(n, true);
  if (start.size() != spec.size()) throw std::logic_error("fit_model: start has the wrong size");
  Problem problem{&data, &spec, &noise, &sigma, used, nullptr, {}, {}, false, 0.0, 0, 0, {}};
  gsl_set_error_handler_off();
  const std::size_t rows = n + 2 * spec.series_count;
  const std::size_t p = spec.size();
  gsl_multifit_nlinear_fdf fdf{};
  fdf.f = residual_callback;
  fdf.df = jacobian_callback;
  fdf.fvv = nullptr;
  fdf.n = rows;
  fdf.p = p;
  fdf.params = &problem;
  gsl_multifit_nlinear_parameters settings = gsl_multifit_nlinear_default_parameters();
  std::unique_ptr<gsl_multifit_nlinear_workspace, WorkspaceDeleter> w(
      gsl_multifit_nlinear_alloc(gsl_multifit_nlinear_trust, &settings, rows, p));
  if (!w) throw NumericalError("gsl_multifit_nlinear_alloc failed");
  gsl_vector_view x0 = gsl_vector_view_array(start.data(), p);
  const int init = gsl_multifit_nlinear_init(&x0.vector, &fdf, w.get());
  if (problem.error) std::rethrow_exception(problem.error);
  gsl::check(init, "fit " + spec.name() + " (gsl_multifit_nlinear_init)");
  int info = 0;
  const int status = gsl_multifit_nlinear_driver(40, 1e-7, 1e-8, 1e-8, nullptr, nullptr, &info, w.get());
  if (problem.error) std::rethrow_exception(problem.error);
  // a step the trust region cannot improve on (already at the optimum, or the iteration cap
  // with the solution settled to the cap's tolerance) is an answer, not a failure
  if (status != GSL_SUCCESS && status != GSL_EMAXITER && status != GSL_ENOPROG) {
    gsl::check(status, "fit " + spec.name() + " (gsl_multifit_nlinear_driver)");
  }
  Fit fit;
  fit.spec = spec;
  fit.used = used;
  fit.theta = to_vector(gsl_multifit_nlinear_position(w.get()));
  fit.iterations = static_cast<int>(gsl_multifit_nlinear_niter(w.get()));
  fit.failed_trials = problem.failed_trials;
  fit.last_failure = problem.last_failure;
  // GSL's driver answers GSL_EMAXITER also when the first iteration finds no step that lowers
  // the cost (info then holds GSL_ENOPROG): that is "no progress", not the iteration cap. A fit
  // whose last trials all failed can pass GSL's small-step test on steps shrunk by the
  // rejections: boxed in by failed solves, not converged.
  const bool no_progress = status == GSL_ENOPROG || (status == GSL_EMAXITER && info == GSL_ENOPROG);
  fit.stop = problem.failed_in_a_row > 0 ? FitStop::boxed_in
             : status == GSL_SUCCESS     ? FitStop::converged
             : no_progress               ? FitStop::no_progress
                                         : FitStop::iteration_limit;
  std::vector<bool> all(n, true);
  fit.e_model = predict_all(data, spec, fit.theta, all);
  fit.residual = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(rows));
  for (std::size_t i = 0; i < n; ++i) {
    if (used[i]) fit.residual(static_cast<Eigen::Index>(i)) = (data.points[i].e - fit.e_model[i]) / sigma[i];
    fit.points += used[i] ? 1 : 0;
    fit.agreeing_sticks += used[i] && data.points[i].e == 0.0 && fit.e_model[i] == 0.0 ? 1 : 0;
  }
  for (std::size_t s = 0; s < spec.series_count; ++s) {
    fit.residual(static_cast<Eigen::Index>(n + 2 * s)) = -fit.theta[spec.viscosity_index(s)] / noise.viscosity_offset;
    fit.residual(static_cast<Eigen::Index>(n + 2 * s + 1)) = -fit.theta[spec.film_index(s)] / noise.film_offset;
  }
  fit.chi2 = fit.residual.squaredNorm();
  fit.dof = fit.points - fit.agreeing_sticks - static_cast<int>(spec.global_count());
  fit.jacobian = whitened_jacobian(data, spec, noise, sigma, fit.theta, fit.e_model, used);
  // Standard errors from (J^T J)^-1 by its eigen-decomposition: a direction whose information
  // is below 1e-12 of the largest is one the data do not see, and a parameter with a share of
  // it (P_gt where every h_min is set by an effect's gap, say) is not identified: +inf, where a
  // pseudo-inverse would report ~0
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(fit.jacobian.transpose() * fit.jacobian);
  const Eigen::VectorXd& information = eig.eigenvalues();
  const Eigen::MatrixXd& directions = eig.eigenvectors();
  const double seen = 1e-12 * information.maxCoeff();
  for (std::size_t k = 0; k < p; ++k) {
    double variance = 0.0, unseen_share = 0.0;
    for (Eigen::Index i = 0; i < information.size(); ++i) {
      const double share = directions(static_cast<Eigen::Index>(k), i) * directions(static_cast<Eigen::Index>(k), i);
      if (information(i) > seen) {
        variance += share / information(i);
      } else {
        unseen_share += share;
      }
    }
    fit.theta_se.push_back(unseen_share > 1e-6 ? std::numeric_limits<double>::infinity() : std::sqrt(variance));
  }
  return fit;
}

HeldOut held_out(const DataSet& data, const Fit& fit, const NoiseModel& noise, const std::vector<double>& sigma,
                 std::size_t series) {
  const ModelSpec& spec = fit.spec;
  const std::size_t n = data.points.size();
  std::vector<bool> mine(n, false);
  std::vector<Eigen::Index> rows;
  for (std::size_t i = 0; i < n; ++i) {
    if (data.series_of[i] == series) {
      mine[i] = true;
      rows.push_back(static_cast<Eigen::Index>(i));
    }
  }
  const Eigen::MatrixXd J = whitened_jacobian(data, spec, noise, sigma, fit.theta, fit.e_model, mine);
  HeldOut h;
  h.residual = Eigen::VectorXd(static_cast<Eigen::Index>(rows.size()));
  for (std::size_t a = 0; a < rows.size(); ++a) {
    const auto i = static_cast<std::size_t>(rows[a]);
    h.points.push_back(i);
    h.residual(static_cast<Eigen::Index>(a)) = (data.points[i].e - fit.e_model[i]) / sigma[i];
  }
  h.covariance = predictive_covariance(J, rows, fit.jacobian, spec, series, noise);
  return h;
}

Eigen::MatrixXd predictive_covariance(const Eigen::MatrixXd& J, const std::vector<Eigen::Index>& rows,
                                      const Eigen::MatrixXd& fit_jacobian, const ModelSpec& spec, std::size_t series,
                                      const NoiseModel& noise) {
  const auto m = static_cast<Eigen::Index>(rows.size());
  const auto g = static_cast<Eigen::Index>(spec.global_count());
  Eigen::MatrixXd Jg(m, g), Jo(m, 2);
  for (Eigen::Index a = 0; a < m; ++a) {
    const Eigen::Index row = rows[static_cast<std::size_t>(a)];
    Jg.row(a) = J.row(row).head(g);
    Jo(a, 0) = J(row, static_cast<Eigen::Index>(spec.viscosity_index(series)));
    Jo(a, 1) = J(row, static_cast<Eigen::Index>(spec.film_index(series)));
  }
  const Eigen::MatrixXd info_matrix = fit_jacobian.transpose() * fit_jacobian;
  const Eigen::MatrixXd cov = info_matrix.completeOrthogonalDecomposition().pseudoInverse().topLeftCorner(g, g);
  const Eigen::Vector2d prior(noise.viscosity_offset * noise.viscosity_offset, noise.film_offset * noise.film_offset);
  return Eigen::MatrixXd::Identity(m, m) + Jo * prior.asDiagonal() * Jo.transpose() + Jg * cov * Jg.transpose();
}

}  // namespace pendular::validation
