#pragma once
/// Owners and helpers for the GSL objects the reference uses (root finding, quadrature). GSL's abort-on-error handler
/// is switched off; a nonzero status becomes a NumericalError with gsl_strerror's text.
#include <exception>
#include <memory>
#include <string>
#include <type_traits>

#include <gsl/gsl_errno.h>
#include <gsl/gsl_integration.h>
#include <gsl/gsl_roots.h>

#include "pendular/errors.hpp"

namespace pendular::gsl {

struct RootSolverDeleter {
  void operator()(gsl_root_fsolver* s) const noexcept { gsl_root_fsolver_free(s); }
};
using RootSolver = std::unique_ptr<gsl_root_fsolver, RootSolverDeleter>;

inline void check(int status, const std::string& what) {
  if (status != GSL_SUCCESS) {
    throw NumericalError(what + ": GSL error " + std::to_string(status) + ": " + gsl_strerror(status));
  }
}

/// A C++ callable as a gsl_function. GSL must not see an exception: one thrown by f is caught,
/// f is not called again (the adapter answers 0) and rethrow() throws it after GSL returns.
template <class F>
class FunctionAdapter {
 public:
  explicit FunctionAdapter(F& f) : f_(&f) {
    fn_.params = this;
    fn_.function = [](double x, void* p) -> double {
      auto* self = static_cast<FunctionAdapter*>(p);
      if (self->error_) return 0.0;
      try {
        return (*self->f_)(x);
      } catch (...) {
        self->error_ = std::current_exception();
        return 0.0;
      }
    };
  }
  FunctionAdapter(const FunctionAdapter&) = delete;
  FunctionAdapter& operator=(const FunctionAdapter&) = delete;
  gsl_function* get() noexcept { return &fn_; }
  void rethrow() const {
    if (error_) std::rethrow_exception(error_);
  }

 private:
  F* f_;
  std::exception_ptr error_;
  gsl_function fn_{};
};

/// Brent's method on f over [lo, hi] (f(lo), f(hi) of opposite signs) to |dx| <= epsabs +
/// epsrel |x|.
template <class F>
double brent_root(F&& f_in, double lo, double hi, double epsabs, double epsrel, const std::string& what,
                  int* iterations = nullptr) {
  gsl_set_error_handler_off();
  FunctionAdapter<std::remove_reference_t<F>> fn(f_in);
  RootSolver solver(gsl_root_fsolver_alloc(gsl_root_fsolver_brent));
  if (!solver) throw NumericalError(what + ": gsl_root_fsolver_alloc failed");
  check(gsl_root_fsolver_set(solver.get(), fn.get(), lo, hi), what);
  int status = GSL_CONTINUE;
  int iter = 0;
  double x = 0.5 * (lo + hi);
  while (status == GSL_CONTINUE && iter < 500) {
    ++iter;
    check(gsl_root_fsolver_iterate(solver.get()), what);
    fn.rethrow();
    x = gsl_root_fsolver_root(solver.get());
    status = gsl_root_test_interval(gsl_root_fsolver_x_lower(solver.get()), gsl_root_fsolver_x_upper(solver.get()),
                                    epsabs, epsrel);
  }
  fn.rethrow();
  check(status, what);
  if (iterations) *iterations = iter;
  return x;
}

struct IntegrationWorkspaceDeleter {
  void operator()(gsl_integration_workspace* w) const noexcept { gsl_integration_workspace_free(w); }
};

/// The integral of a smooth f over [a, b] by adaptive 61-point Gauss-Kronrod (GSL QAG) to
/// |error| <= max(epsabs, epsrel |integral|).
template <class F>
double integrate(F&& f_in, double a, double b, double epsabs, double epsrel, const std::string& what) {
  gsl_set_error_handler_off();
  constexpr std::size_t intervals = 200;
  std::unique_ptr<gsl_integration_workspace, IntegrationWorkspaceDeleter> w(gsl_integration_workspace_alloc(intervals));
  if (!w) throw NumericalError(what + ": gsl_integration_workspace_alloc failed");
  FunctionAdapter<std::remove_reference_t<F>> fn(f_in);
  double result = 0.0, error = 0.0;
  const int status =
      gsl_integration_qag(fn.get(), a, b, epsabs, epsrel, intervals, GSL_INTEG_GAUSS61, w.get(), &result, &error);
  fn.rethrow();
  check(status, what);
  return result;
}

}  // namespace pendular::gsl
