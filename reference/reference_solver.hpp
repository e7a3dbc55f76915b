#pragma once
/// The reference solver: the collision model integrated by SUNDIALS CVODE (Adams, fixed-point
/// iteration) with every change of the physics located as a CVODE root (DESIGN.md §2).
#include "src/case.hpp"
#include "src/outcome.hpp"

namespace pendular {

/// Solves one collision at impact speed v0 [m/s] with the case's tolerance (solver.rtol).
/// Precondition: validate(c) passed, v0 > 0 and finite. Throws NumericalError with CVODE's
/// diagnosis if the integration fails.
Outcome solve_reference(const Case& c, double v0);

}  // namespace pendular
