#include "src/outcome_builder.hpp"

#include <cmath>
#include <limits>
#include <utility>

namespace pendular {

OutcomeBuilder::OutcomeBuilder(const CollisionModel& model, const OutcomeRules& rules)
    : model_(model), rules_(rules), t_contact_(std::numeric_limits<double>::quiet_NaN()) {
  const Case& c = model.collision_case();
  out_.v0 = model.v0();
  out_.St = stokes_number(c, out_.v0);
  out_.Ca = capillary_number(c, out_.v0);
  out_.rtol = rules.rtol;
  out_.closest_gap = std::numeric_limits<double>::quiet_NaN();
}

void OutcomeBuilder::event(EventKind kind, double t, double h, double v) {
  out_.events.push_back({kind, t, h, v});
  if (kind == EventKind::solid_contact) t_contact_ = t;
  if (kind == EventKind::contact_end) out_.contact_duration = t - t_contact_;
  if (kind == EventKind::switch_off && std::isnan(out_.closest_gap)) out_.closest_gap = h;
}

Outcome OutcomeBuilder::finish(const Ending& end, const SolverStats& stats) {
  const Case& c = model_.collision_case();
  out_.rebound = end.rebound;
  out_.e = end.e;
  out_.t_final = end.t;
  out_.gap_final = end.gap;
  out_.v_striker_final = end.v_striker;
  out_.v_target_final = end.v_target;
  out_.signed_outcome = signed_outcome_of(end.rebound, end.e, end.approaching, end.gap, rules_.signed_outcome_gap);
  if (std::isnan(out_.closest_gap)) {
    const bool final_gap = rules_.closest_gap == OutcomeRules::ClosestGapFallback::final_gap || end.approaching;
    out_.closest_gap = final_gap ? end.gap : 0.0;
  }
  const double m_i = mass(c.striker), m_j = mass(c.target);
  out_.energy.initial_kinetic = model_.initial_kinetic_energy();
  out_.energy.final_kinetic = 0.5 * m_i * end.v_striker * end.v_striker + 0.5 * m_j * end.v_target * end.v_target;
  out_.energy.viscous_work = end.viscous_work;
  out_.energy.contact_work = end.contact_work;
  out_.stats = stats;
  return std::move(out_);
}

}  // namespace pendular
