#include "sweep/solve.hpp"

#include "reference/closed_form.hpp"
#include "reference/reference_solver.hpp"
#include "dem/dem.hpp"
#include "src/case_io.hpp"
#include "src/io/metadata.hpp"
#include "pendular/errors.hpp"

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

nlohmann::json solve_json(const Case& c, const Outcome& o, SolverKind solver) {
  nlohmann::json j = to_json(o);
  j["solver"] = std::string(to_string(solver));
  if (solver == SolverKind::dem) {
    j["dem"] = to_json(c)["solver"]["dem"];
    j["dem"]["start_gap"] = dem_start_gap(c, o.v0);
    j["dem"]["steps"] = o.stats.steps;
  }
  j["case"] = to_json(c);
  j["build"] = io::build_metadata();
  return j;
}

}  // namespace pendular
