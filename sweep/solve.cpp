#include "sweep/solve.hpp"

#include "reference/closed_form.hpp"
#include "reference/reference_solver.hpp"
#include "dem/dem.hpp"
#include "src/errors.hpp"

namespace pendular {

SolverKind parse_solver(std::string_view name) { return parse_choice(solver_kinds, "--solver", name); }

Outcome solve(const Case& c, double v0, SolverKind solver) {
  require_supported(c, solver);
  switch (solver) {
    case SolverKind::reference: return solve_reference(c, v0);
    case SolverKind::closed_form: return solve_closed_form(c, v0);
    case SolverKind::dem: return solve_dem(c, v0);
  }
  return solve_reference(c, v0);
}

}  // namespace pendular
