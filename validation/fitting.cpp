#include "validation/fitting.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <gsl/gsl_blas.h>
#include <gsl/gsl_multifit_nlinear.h>

#include "reference/closed_form.hpp"
#include "pendular/errors.hpp"
#include "src/gsl_raii.hpp"

namespace pendular::validation {
namespace {

struct WorkspaceDeleter {
  void operator()(gsl_multifit_nlinear_workspace* w) const noexcept { gsl_multifit_nlinear_free(w); }
};
struct MatrixDeleter {
  void operator()(gsl_matrix* m) const noexcept { gsl_matrix_free(m); }
};

struct Problem {
  const std::vector<Measurement>* points;
  FitParameter param;
  std::vector<double> sigma;  ///< held fixed during one least-squares solve
  std::exception_ptr error;
};

/// The point's sigma at a parameter value, before any floor (0 where e(St) is flat and no
/// e_sigma is given).
double raw_sigma(const Measurement& m, FitParameter p, double value, bool weighted) {
  if (!weighted) return 1.0;
  double var = std::isnan(m.e_sigma) ? 0.0 : m.e_sigma * m.e_sigma;
  if (!std::isnan(m.v0_sigma)) {
    Measurement lo = m, hi = m;
    const double dv = 1e-4 * m.v0;
    lo.v0 -= dv;
    hi.v0 += dv;
    const double slope = (model_restitution(hi, p, value) - model_restitution(lo, p, value)) / (2 * dv);
    var += slope * slope * m.v0_sigma * m.v0_sigma;
  }
  return std::sqrt(var);
}

/// Residuals (model - measured)/sigma in the log of the parameter (positivity).
int residuals(const gsl_vector* x, void* params, gsl_vector* f) {
  auto* pr = static_cast<Problem*>(params);
  try {
    const double value = std::exp(gsl_vector_get(x, 0));
    for (std::size_t i = 0; i < pr->points->size(); ++i) {
      const Measurement& m = (*pr->points)[i];
      gsl_vector_set(f, i, (model_restitution(m, pr->param, value) - m.e) / pr->sigma[i]);
    }
  } catch (...) {
    pr->error = std::current_exception();
    return GSL_EBADFUNC;
  }
  return GSL_SUCCESS;
}

/// Sigmas at a parameter value with a floor: a point whose only uncertainty comes through a
/// flat e(St) (the spheres stick there) gets the median of the other points' sigmas, so that
/// it neither dominates nor drops out of the fit.
std::vector<double> sigmas_at(const std::vector<Measurement>& points, FitParameter p, double value, bool weighted) {
  std::vector<double> sigma, positive;
  for (const Measurement& m : points) {
    sigma.push_back(raw_sigma(m, p, value, weighted));
    if (sigma.back() > 0.0) positive.push_back(sigma.back());
  }
  double floor = 0.0;
  if (!positive.empty()) {
    std::nth_element(positive.begin(), positive.begin() + positive.size() / 2, positive.end());
    floor = positive[positive.size() / 2];
  } else {
    floor = 1e-3;  // every point flat here: any floor gives the same minimiser
  }
  for (double& s : sigma) {
    if (s <= 0.0) s = floor;
  }
  return sigma;
}

}  // namespace

FitParameter parse_fit_parameter(const std::string& name) {
  if (name == "glass_transition_pressure") return FitParameter::glass_transition_pressure;
  if (name == "roughness") return FitParameter::roughness;
  throw InputError("--param = \"" + name + "\" is not allowed; allowed: glass_transition_pressure, roughness");
}

std::string to_string(FitParameter p) {
  return p == FitParameter::glass_transition_pressure ? "glass_transition_pressure" : "roughness";
}

double model_restitution(const Measurement& m, FitParameter p, double value) {
  Case c = m.collision;
  if (p == FitParameter::glass_transition_pressure) {
    c.model.min_separation = MinSeparation::glass_transition;
    c.model.glass_transition_pressure = value;
  } else {
    c.model.min_separation = MinSeparation::constant;
    c.model.roughness = value;
  }
  return solve_closed_form(c, m.v0).e;
}

FitResult fit_parameter(const std::vector<Measurement>& points, FitParameter p) {
  if (points.empty()) throw InputError("fit: no data points");
  std::vector<int> unweighted_lines;
  for (const Measurement& m : points) {
    if (std::isnan(m.e_sigma) && std::isnan(m.v0_sigma)) unweighted_lines.push_back(m.line);
  }
  if (!unweighted_lines.empty() && unweighted_lines.size() != points.size()) {
    throw InputError(
        fmt::format("fit: the points on lines {} have neither e_sigma nor v0_sigma while others do; "
                    "give them an uncertainty (or none to all, for an unweighted fit)",
                    fmt::join(unweighted_lines, ", ")));
  }
  const bool weighted = unweighted_lines.empty();
  bool any_rebound = false;
  for (const Measurement& m : points) any_rebound = any_rebound || m.e > 0.0;
  if (!any_rebound) {
    throw InputError("fit: every point has e = 0; e(St) carries no information on the parameter there");
  }
  Problem problem{&points, p, {}, nullptr};
  gsl_set_error_handler_off();
  const std::size_t n = points.size();
  gsl_multifit_nlinear_fdf fdf{};
  fdf.f = residuals;
  fdf.df = nullptr;  // forward differences
  fdf.fvv = nullptr;
  fdf.n = n;
  fdf.p = 1;
  fdf.params = &problem;
  gsl_multifit_nlinear_parameters settings = gsl_multifit_nlinear_default_parameters();
  std::unique_ptr<gsl_multifit_nlinear_workspace, WorkspaceDeleter> w(
      gsl_multifit_nlinear_alloc(gsl_multifit_nlinear_trust, &settings, n, 1));
  if (!w) throw NumericalError("gsl_multifit_nlinear_alloc failed");
  // start from the best of a coarse scan in log space (e(St) is flat where the spheres stick,
  // so a local method started there would not move)
  double h0_min = points.front().collision.liquid.film_thickness;
  for (const Measurement& m : points) h0_min = std::min(h0_min, m.collision.liquid.film_thickness);
  const double scan_lo = p == FitParameter::glass_transition_pressure ? std::log(1e4) : std::log(1e-8);
  const double scan_hi = p == FitParameter::glass_transition_pressure ? std::log(1e11) : std::log(0.99 * h0_min);
  double x0_data = scan_lo, best = std::numeric_limits<double>::infinity();
  for (int k = 0; k <= 60; ++k) {
    const double theta = scan_lo + (scan_hi - scan_lo) * k / 60.0;
    double chi2 = 0.0;
    const auto sigma = sigmas_at(points, p, std::exp(theta), weighted);
    for (std::size_t i = 0; i < points.size(); ++i) {
      const double r = (model_restitution(points[i], p, std::exp(theta)) - points[i].e) / sigma[i];
      chi2 += r * r;
    }
    if (chi2 < best) {
      best = chi2;
      x0_data = theta;
    }
  }
  // Iteratively reweighted: the sigmas depend on the slope of e(St) at the parameter, so they
  // are held fixed for each solve and re-evaluated at its result (three rounds).
  int info = 0;
  for (int round = 0; round < 3; ++round) {
    problem.sigma = sigmas_at(points, p, std::exp(x0_data), weighted);
    gsl_vector_view x0 = gsl_vector_view_array(&x0_data, 1);
    gsl::check(gsl_multifit_nlinear_init(&x0.vector, &fdf, w.get()), "gsl_multifit_nlinear_init");
    const int status = gsl_multifit_nlinear_driver(200, 1e-10, 1e-10, 1e-12, nullptr, nullptr, &info, w.get());
    if (problem.error) std::rethrow_exception(problem.error);
    // restarted at the optimum of the previous round, a trust-region solver can reject every
    // step (no progress is possible): its position is then the answer
    const bool settled = round > 0 && (status == GSL_EMAXITER || status == GSL_ENOPROG);
    if (!settled) gsl::check(status, "fit (gsl_multifit_nlinear_driver)");
    x0_data = gsl_vector_get(gsl_multifit_nlinear_position(w.get()), 0);
  }
  FitResult r;
  r.param = p;
  r.series = "all";
  r.weighted = weighted;
  r.iterations = static_cast<int>(gsl_multifit_nlinear_niter(w.get()));
  const double theta = gsl_vector_get(gsl_multifit_nlinear_position(w.get()), 0);
  r.value = std::exp(theta);
  const gsl_vector* f = gsl_multifit_nlinear_residual(w.get());
  gsl_blas_ddot(f, f, &r.chi2);
  r.dof = static_cast<int>(n) - 1;
  r.chi2_dof = r.dof > 0 ? r.chi2 / r.dof : std::nan("");
  std::unique_ptr<gsl_matrix, MatrixDeleter> covar(gsl_matrix_alloc(1, 1));
  gsl::check(gsl_multifit_nlinear_covar(gsl_multifit_nlinear_jac(w.get()), 0.0, covar.get()),
             "gsl_multifit_nlinear_covar");
  double var_theta = gsl_matrix_get(covar.get(), 0, 0);
  if (!weighted) var_theta *= r.dof > 0 ? r.chi2_dof : std::nan("");
  r.stderr_value = r.value * std::sqrt(var_theta);
  for (const Measurement& m : points) {
    r.St.push_back(stokes_number(m.collision, m.v0));
    r.e_measured.push_back(m.e);
    r.e_model.push_back(model_restitution(m, p, r.value));
    r.sigma.push_back(problem.sigma[r.sigma.size()]);
    r.residual.push_back((r.e_model.back() - m.e) / r.sigma.back());
    r.point_series.push_back(m.series);
  }
  return r;
}

}  // namespace pendular::validation
