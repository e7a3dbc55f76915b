#pragma once
/// The critical Stokes number St_c, the boundary between e = 0 and e > 0, by GSL Brent root
/// finding on the signed outcome (e above St_c, minus the missing distance to h0 below it).
#include "sweep/solve.hpp"

namespace pendular {

struct CriticalResult {
  double St_c = 0.0;
  double v0_c = 0.0;        ///< impact speed at St_c [m/s]
  int solves = 0;           ///< collision solves used, bracketing included
  int iterations = 0;       ///< Brent iterations
  double bracket_lo = 0.0;  ///< St with e = 0 where Brent started
  double bracket_hi = 0.0;  ///< St with e > 0 where Brent started
  double rel_tol = 0.0;     ///< requested relative accuracy of St_c
};

/// Brackets St_c by doubling or halving from St = 1, then refines it to |dSt| <= rel_tol St.
/// Throws InputError if the case rebounds (or sticks) over the whole range 1e-6 <= St <= 1e8.
CriticalResult find_critical(const Case& c, SolverKind solver, double rel_tol = 1e-11);

}  // namespace pendular
