#pragma once
/// One entry point for a collision solve by any of the solvers, and for the searches over St.
#include <string_view>

#include <nlohmann/json.hpp>

#include "src/capabilities.hpp"
#include "src/case.hpp"
#include "src/outcome.hpp"

namespace pendular {

/// Parses "reference" | "closed-form" | "dem"; throws InputError naming --solver otherwise.
SolverKind parse_solver(std::string_view name);

/// One collision at impact speed v0 [m/s]; `dem` uses case.solver.dem. Throws InputError with
/// unsupported()'s reason where the solver cannot run the case.
Outcome solve(const Case& c, double v0, SolverKind solver);

/// One solve as `collide --json` prints it: the outcome, the solver (with the DEM's settings, start
/// gap and steps), the case and the build.
nlohmann::json solve_json(const Case& c, const Outcome& o, SolverKind solver);

}  // namespace pendular
