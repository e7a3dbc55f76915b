#pragma once
/// CVODE's own counters of an integration, added into the reference's SolverStats.
#include <cvode/cvode.h>

#include "reference/sundials_raii.hpp"
#include "src/outcome.hpp"

namespace pendular::sundials {

/// Adds the counters of CVODE memory `mem` since its last (re)initialisation to `s` (not restarts).
inline void add_counters(void* mem, SolverStats& s) {
  long n = 0;
  check(CVodeGetNumSteps(mem, &n), "CVodeGetNumSteps");
  s.steps += n;
  check(CVodeGetNumRhsEvals(mem, &n), "CVodeGetNumRhsEvals");
  s.rhs_evals += n;
  check(CVodeGetNumGEvals(mem, &n), "CVodeGetNumGEvals");
  s.root_evals += n;
  check(CVodeGetNumErrTestFails(mem, &n), "CVodeGetNumErrTestFails");
  s.error_test_failures += n;
  check(CVodeGetNumNonlinSolvIters(mem, &n), "CVodeGetNumNonlinSolvIters");
  s.nonlinear_iterations += n;
  check(CVodeGetNumNonlinSolvConvFails(mem, &n), "CVodeGetNumNonlinSolvConvFails");
  s.nonlinear_convergence_failures += n;
}

}  // namespace pendular::sundials
