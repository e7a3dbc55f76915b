#include "src/outcome.hpp"

namespace pendular {

std::string outcome_label(const Outcome& o) { return o.rebound ? "rebound" : "agglomerated"; }

double signed_outcome_of(bool rebound, double e, bool approaching, double gap, double film_thickness) noexcept {
  if (rebound) return e;
  const double u = gap / film_thickness;
  return approaching ? -1.0 - u : -(1.0 - u);
}

nlohmann::json to_json(const Outcome& o) {
  nlohmann::json events = nlohmann::json::array();
  for (const EventRecord& ev : o.events) {
    events.push_back({{"name", to_string(ev.kind)}, {"t", ev.t}, {"h", ev.h}, {"v", ev.v}});
  }
  const SolverStats& s = o.stats;
  return {
      {"St", o.St},
      {"Ca", o.Ca},
      {"v0", o.v0},
      {"e", o.e},
      {"outcome", outcome_label(o)},
      {"v_striker_final", o.v_striker_final},
      {"v_target_final", o.v_target_final},
      {"t_final", o.t_final},
      {"gap_final", o.gap_final},
      {"events", events},
      {"contact_duration", o.contact_duration},
      {"max_overlap", o.max_overlap},
      {"closest_gap", o.closest_gap},
      {"signed_outcome", o.signed_outcome},
      {"energy",
       {{"initial_kinetic", o.energy.initial_kinetic},
        {"final_kinetic", o.energy.final_kinetic},
        {"viscous_work", o.energy.viscous_work},
        {"contact_work", o.energy.contact_work},
        {"relative_residual", o.energy.relative_residual()}}},
      {"stats",
       {{"steps", s.steps},
        {"rhs_evals", s.rhs_evals},
        {"root_evals", s.root_evals},
        {"error_test_failures", s.error_test_failures},
        {"nonlinear_iterations", s.nonlinear_iterations},
        {"nonlinear_convergence_failures", s.nonlinear_convergence_failures},
        {"restarts", s.restarts},
        {"rtol", o.rtol}}},
  };
}

}  // namespace pendular
