#pragma once
/// One entry point for a collision solve by any of the solvers, and for the searches over St.
#include <string_view>

#include "src/capabilities.hpp"
#include "src/case.hpp"
#include "src/outcome.hpp"

namespace pendular {

/// Parses "reference" | "closed-form" | "dem"; throws InputError naming --solver otherwise.
SolverKind parse_solver(std::string_view name);

/// One collision at impact speed v0 [m/s]; `dem` uses case.solver.dem. Throws InputError with
/// unsupported()'s reason where the solver cannot run the case.
Outcome solve(const Case& c, double v0, SolverKind solver);

}  // namespace pendular
