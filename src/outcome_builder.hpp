#pragma once
/// One Outcome, filled in as a solver goes: the events as they happen, then the read-out once.
/// Every integrator (the CVODE reference, the DEM's plain and event-aware schemes) reports
/// through it, so that contact duration, closest gap, final state, energy account and signed
/// outcome follow one set of rules. Where the solvers read differently today, the rule is a
/// parameter (OutcomeRules) and each solver states its own.
#include <algorithm>
#include <vector>

#include "src/collision_model.hpp"
#include "src/outcome.hpp"

namespace pendular {

/// The read-out rules where the solvers differ.
struct OutcomeRules {
  /// closest_gap when no switch_off was recorded (the film never switched off before contact).
  enum class ClosestGapFallback {
    /// the final gap if the collision ended approaching, else 0 (the reference: a rebound or
    /// an arrest while separating passed through contact, so the closest gap was 0)
    final_gap_if_approaching,
    final_gap,  ///< the final gap whatever the direction (the DEM)
  };
  ClosestGapFallback closest_gap = ClosestGapFallback::final_gap_if_approaching;
  /// The gap the signed outcome measures the missing distance against: the reference reads at
  /// model.readout_gap() (the rupture distance with a bridge, else h0); the DEM at h0.
  double signed_outcome_gap = 0.0;
  /// The outcome's rtol: the reference's CVODE tolerance; NaN for the DEM, which has none.
  double rtol = 0.0;
};

/// Where and how a solve ended, as the solver read it.
struct Ending {
  bool rebound = false;
  double e = 0.0;            ///< restitution coefficient as the solver's read-out gives it
  bool approaching = false;  ///< the collision ended in an approach phase (signed outcome, closest gap)
  double t = 0.0;            ///< end time [s]
  double gap = 0.0;          ///< gap at the end [m]
  double v_striker = 0.0;    ///< [m/s]
  double v_target = 0.0;     ///< [m/s]
  /// The work integrals of the state [J]; NaN where the solver keeps none (the DEM).
  double viscous_work = 0.0;
  double contact_work = 0.0;
};

class OutcomeBuilder {
 public:
  /// Starts the outcome of the collision `model` describes: v0, St, Ca, rtol; closest_gap NaN
  /// until a switch_off or the read-out sets it.
  OutcomeBuilder(const CollisionModel& model, const OutcomeRules& rules);

  /// Records an event at time t, gap h and approach speed v. A switch_off sets the closest gap
  /// (the first one: the film stops acting there), a solid_contact starts the contact clock and
  /// a contact_end reads the contact duration off it (the last contact's).
  void event(EventKind kind, double t, double h, double v);
  /// The overlap a max_overlap event reports (the reference: the last event's, exactly).
  void set_max_overlap(double delta) noexcept { out_.max_overlap = delta; }
  /// A running maximum of the overlap over steps (the DEM).
  [[gnu::always_inline]] void note_overlap(double delta) noexcept {
    out_.max_overlap = std::max(out_.max_overlap, delta);
  }
  [[nodiscard]] const std::vector<EventRecord>& events() const noexcept { return out_.events; }

  /// The read-out: final state, signed outcome, closest gap fallback and energy account
  /// (KE_final = m_i v_i^2 / 2 + m_j v_j^2 / 2 from the final velocities), with the stats.
  /// Hands the outcome over: call it once, last.
  [[nodiscard]] Outcome finish(const Ending& end, const SolverStats& stats);

 private:
  const CollisionModel& model_;
  OutcomeRules rules_;
  Outcome out_;
  double t_contact_;  ///< time of the last solid contact [s], NaN before the first
};

}  // namespace pendular
