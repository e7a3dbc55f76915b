#pragma once
/// Owners and helpers for the GSL objects the reference uses. GSL's abort-on-error handler is
/// switched off; a nonzero status becomes a NumericalError with gsl_strerror's text.
#include <exception>
#include <memory>
#include <string>
#include <type_traits>

#include <gsl/gsl_errno.h>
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

/// Brent's method on f over [lo, hi] (f(lo), f(hi) of opposite signs) to |dx| <= epsabs +
/// epsrel |x|. f must not throw: a throwing f is caught, the search stops and it is rethrown.
template <class F>
double brent_root(F&& f_in, double lo, double hi, double epsabs, double epsrel, const std::string& what,
                  int* iterations = nullptr) {
  gsl_set_error_handler_off();
  struct Closure {
    std::remove_reference_t<F>* f;
    std::exception_ptr error;
  } closure{&f_in, nullptr};
  gsl_function fn;
  fn.params = &closure;
  fn.function = [](double x, void* p) -> double {
    auto* c = static_cast<Closure*>(p);
    if (c->error) return 0.0;
    try {
      return (*c->f)(x);
    } catch (...) {
      c->error = std::current_exception();
      return 0.0;
    }
  };
  RootSolver solver(gsl_root_fsolver_alloc(gsl_root_fsolver_brent));
  if (!solver) throw NumericalError(what + ": gsl_root_fsolver_alloc failed");
  check(gsl_root_fsolver_set(solver.get(), &fn, lo, hi), what);
  int status = GSL_CONTINUE;
  int iter = 0;
  double x = 0.5 * (lo + hi);
  while (status == GSL_CONTINUE && iter < 500) {
    ++iter;
    check(gsl_root_fsolver_iterate(solver.get()), what);
    if (closure.error) std::rethrow_exception(closure.error);
    x = gsl_root_fsolver_root(solver.get());
    status = gsl_root_test_interval(gsl_root_fsolver_x_lower(solver.get()), gsl_root_fsolver_x_upper(solver.get()),
                                    epsabs, epsrel);
  }
  if (closure.error) std::rethrow_exception(closure.error);
  check(status, what);
  if (iterations) *iterations = iter;
  return x;
}

}  // namespace pendular::gsl
