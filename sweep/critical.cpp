#include "sweep/critical.hpp"

#include <fmt/format.h>

#include "pendular/errors.hpp"
#include "src/gsl_raii.hpp"

namespace pendular {

CriticalResult find_critical(const Case& c, SolverKind solver, double rel_tol) {
  CriticalResult r;
  r.rel_tol = rel_tol;
  auto signed_outcome = [&](double St) {
    ++r.solves;
    return solve(c, impact_speed(c, St), solver).signed_outcome;
  };
  double lo = 1.0, hi = 1.0;
  double f = signed_outcome(1.0);
  if (f > 0.0) {
    while (f > 0.0) {
      hi = lo;
      lo *= 0.5;
      if (lo < 1e-6)
        throw InputError(fmt::format("no critical Stokes number: case {} rebounds down to St = {}", c.name, lo));
      f = signed_outcome(lo);
    }
  } else {
    while (f <= 0.0) {
      lo = hi;
      hi *= 2.0;
      if (hi > 1e8)
        throw InputError(fmt::format("no critical Stokes number: case {} does not rebound up to St = {}", c.name, hi));
      f = signed_outcome(hi);
    }
  }
  r.bracket_lo = lo;
  r.bracket_hi = hi;
  r.St_c = gsl::brent_root(signed_outcome, lo, hi, 0.0, rel_tol, "critical Stokes number", &r.iterations);
  r.v0_c = impact_speed(c, r.St_c);
  return r;
}

}  // namespace pendular
