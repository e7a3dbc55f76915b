#pragma once
/// What one collision solve reports (St, Ca, v0, e, outcome, final velocities, events,
/// contact duration, maximum overlap, closest gap, solver statistics, energy account).
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "src/collision_model.hpp"

namespace pendular {

struct EventRecord {
  EventKind kind;
  double t;  ///< time after film contact [s]
  double h;  ///< gap [m] (negative: overlap)
  double v;  ///< approach speed -dh/dt [m/s]
};

/// Kinetic energy lost = viscous work + contact dissipation, closing to the solver tolerance.
struct EnergyAccount {
  double initial_kinetic = 0.0;  ///< [J]
  double final_kinetic = 0.0;    ///< [J]
  double viscous_work = 0.0;     ///< integral of F_visc v dt [J]
  double contact_work = 0.0;     ///< integral of F_contact d(delta)/dt dt [J]
  /// (KE_initial - KE_final - viscous - contact) / KE_initial [-]
  [[nodiscard]] double relative_residual() const noexcept {
    return (initial_kinetic - final_kinetic - viscous_work - contact_work) / initial_kinetic;
  }
};

struct SolverStats {
  long steps = 0;
  long rhs_evals = 0;
  long root_evals = 0;
  long error_test_failures = 0;
  long nonlinear_iterations = 0;
  long nonlinear_convergence_failures = 0;
  long restarts = 0;  ///< CVodeReInit calls, one per change of phase
};

struct Outcome {
  double St = 0.0;
  double Ca = 0.0;
  double v0 = 0.0;               ///< [m/s]
  double e = 0.0;                ///< separation speed at h = h0 over v0; 0 when agglomerated
  bool rebound = false;          ///< "rebound" or "agglomerated"
  double v_striker_final = 0.0;  ///< [m/s] at the end (separation, arrest or time limit)
  double v_target_final = 0.0;   ///< [m/s]
  double t_final = 0.0;          ///< [s] after film contact
  double gap_final = 0.0;        ///< [m]
  std::vector<EventRecord> events;
  double contact_duration = 0.0;  ///< solid contact start to end [s]; 0 for instantaneous
  double max_overlap = 0.0;       ///< [m]
  /// The closest gap reached before solid contact while the film acted: the switch-off gap
  /// when the viscous force switched off, else the gap where the approach arrested [m].
  double closest_gap = 0.0;
  /// e when it rebounds; otherwise minus the missing distance to h0 as a fraction of h0
  /// (arrest while separating: -(h0 - h)/h0 in (-1, 0); arrest while approaching: -1 - h/h0).
  /// Continuous across the rebound/agglomeration boundary, for bracketing St_c.
  double signed_outcome = 0.0;
  EnergyAccount energy;
  SolverStats stats;
  double rtol = 0.0;
};

[[nodiscard]] std::string outcome_label(const Outcome& o);
/// Signed outcome from where a collision ended (see Outcome::signed_outcome).
[[nodiscard]] double signed_outcome_of(bool rebound, double e, bool approaching, double gap,
                                       double film_thickness) noexcept;
nlohmann::json to_json(const Outcome& o);

}  // namespace pendular
