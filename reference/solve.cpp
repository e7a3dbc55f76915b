#include "reference/solve.hpp"

#include <string>

#include "reference/closed_form.hpp"
#include "reference/reference_solver.hpp"
#include "src/dem.hpp"
#include "src/errors.hpp"

namespace pendular {

std::string_view to_string(SolverKind s) {
  switch (s) {
    case SolverKind::reference: return "reference";
    case SolverKind::closed_form: return "closed-form";
    case SolverKind::dem: return "dem";
  }
  return "?";
}

SolverKind parse_solver(std::string_view name) {
  if (name == "reference") return SolverKind::reference;
  if (name == "closed-form") return SolverKind::closed_form;
  if (name == "dem") return SolverKind::dem;
  throw InputError("--solver = \"" + std::string(name) + "\" is not allowed; allowed: reference, closed-form, dem");
}

Outcome solve(const Case& c, double v0, SolverKind solver) {
  switch (solver) {
    case SolverKind::reference: return solve_reference(c, v0);
    case SolverKind::closed_form: return solve_closed_form(c, v0);
    case SolverKind::dem: return solve_dem(c, v0);
  }
  return solve_reference(c, v0);
}

}  // namespace pendular
