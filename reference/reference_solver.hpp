#pragma once
/// The reference solver: the collision model integrated by SUNDIALS CVODE (Adams, fixed-point
/// iteration) with every change of the physics located as a CVODE root (docs/model.md).
#include <functional>
#include <vector>

#include "src/case.hpp"
#include "src/outcome.hpp"

namespace pendular {

/// One sample of a solve's dense output.
struct ReferenceSample {
  double t;    ///< the requested time [s] after film contact
  double gap;  ///< h [m]
  State y;     ///< the state in time coordinates (displacements, velocities, work integrals)
};

/// Asks one solve for its state at a list of times, from CVODE's interpolant of the step that
/// contains each (to the solver's tolerance, as a solve stopped there would give it). The solve
/// takes the steps it takes without an observer. A time after the end of the solve (arrest,
/// separation, time limit) gets the final state, with the final gap of the outcome; a time
/// before the start gets the initial state.
struct ReferenceObserver {
  std::vector<double> times;                            ///< ascending [s]
  std::function<void(const ReferenceSample&)> observe;  ///< called once per time, in order
};

/// Solves one collision at impact speed v0 [m/s] with the case's tolerance (solver.rtol),
/// reporting the states `observer` asks for, if given.
/// Precondition: validate(c) passed, v0 > 0 and finite, observer->times ascending. Throws
/// NumericalError with CVODE's diagnosis if the integration fails.
Outcome solve_reference(const Case& c, double v0, const ReferenceObserver* observer = nullptr);

}  // namespace pendular
