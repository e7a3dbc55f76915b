#pragma once
/// The wet binary collision as a sequence of phases (docs/model.md): film contact -> viscous
/// approach -> h_min switch-off -> solid contact -> contact end -> h_min switch-on -> separation
/// at h = h0, or arrest in the film. Solver-neutral: integrators see a state vector, a
/// right-hand side per phase, the phase's event functions and the transition at each event.
#include <array>
#include <optional>
#include <span>
#include <string_view>
#include <vector>

#include "src/case.hpp"
#include "src/effects.hpp"
#include "src/kernels/contact.hpp"
#include "src/kernels/effects.hpp"
#include "src/kernels/lubrication.hpp"
#include "src/kernels/min_separation.hpp"

namespace pendular {

enum class Phase {
  free_approach,    ///< h > h0: no force
  film_approach,    ///< h_min < h < h0, approaching: viscous force on
  cutoff_approach,  ///< 0 < h < h_min, approaching: viscous force off, free flight
  contact,          ///< solid contact (Hertz), viscous force off
  cutoff_recede,    ///< 0 < h < h_min, separating: viscous force off
  film_recede,      ///< h_min < h < h0, separating: viscous force on
  bridge_recede,    ///< h0 < h < S_c, separating: the liquid bridge (capillary, bridge-stretch)
  finished,
};

enum class EventKind {
  film_contact,   ///< h = h0 while approaching
  switch_off,     ///< h = h_min(v) while approaching: viscous force off
  solid_contact,  ///< h = 0 while approaching
  max_overlap,    ///< d(delta)/dt = 0 in contact (recorded, changes nothing)
  contact_end,    ///< contact force back to zero (h = 0, or F = 0 when clipped)
  switch_on,      ///< h = h_min(v) while separating: viscous force on
  separation,     ///< h = h0 while separating: e is read here (unless a bridge holds on)
  rupture,        ///< h = S_c while separating with a bridge: e is read here
  arrest,         ///< relative speed below arrest_fraction * v0 in the film
  time_limit,     ///< t reaches model.time_limit
};

std::string_view to_string(EventKind k);
std::string_view to_string(Phase p);

/// The relative speed, as a fraction of v0, below which a collision counts as arrested in the
/// film: max(arrest_fraction, rtol / 100), so that it stays above what the integrator resolves
/// (its absolute velocity tolerance is rtol v0 / 1000). The speed only decays exponentially (or
/// algebraically near h0 with the Davis factor) and never reaches zero; any exit speed it could
/// still reach is below the threshold: e < 1e-12 at the default rtol = 1e-12, far under the
/// 1e-9 accuracy the reference claims.
inline constexpr double arrest_fraction = 1e-12;
[[nodiscard]] double arrest_threshold(double rtol) noexcept;
/// Whether the spheres separate in phase p (after solid contact).
[[nodiscard]] bool is_receding(Phase p) noexcept;

/// Layout of the state vector: displacements of both spheres from their starting positions,
/// their velocities, and two work integrals for the energy account.
namespace state {
inline constexpr int x_striker = 0;     ///< displacement of sphere i [m]
inline constexpr int x_target = 1;      ///< displacement of sphere j [m]
inline constexpr int v_striker = 2;     ///< velocity of sphere i [m/s]
inline constexpr int v_target = 3;      ///< velocity of sphere j [m/s]
inline constexpr int viscous_work = 4;  ///< integral of F_visc v dt [J]
inline constexpr int contact_work = 5;  ///< integral of F_contact d(delta)/dt dt [J]
inline constexpr int size = 6;
}  // namespace state
using State = std::array<double, state::size>;

/// Coordinates of the Hertz contact phase. In time t and overlap delta the Hertz force with its
/// delta^{1/4} damping is not smooth where contact starts and ends (d/dt delta^{1/4} is
/// infinite at delta = 0), which costs an integrator hundreds of steps and most of its error.
/// With q = delta^{1/4}, r = q / L^{1/4}, and a Sundman-type clock
///   dt/dsigma = T r^3 / (r^3 + b^3)   (b = 1: ~T in the bulk, ~T r^3/b^3 near the ends)
/// the phase is smooth through both ends:
///   dq/dsigma = v T / (4 L^{3/4} (r^3 + b^3)),  dv_k/dsigma = -+ F(q^4, v) (dt/dsigma) / m_k,
/// with L, T the Hertz length and time scales of the impact speed.
/// In this phase the state slots x_striker and x_target hold q and t; the centre of mass moves
/// uniformly and gives both positions back at the end.
struct ContactFrame {
  double length;               ///< L = v T [m]
  double time;                 ///< T = (m* / (K sqrt v))^{2/5} [s], K = 4/3 Y* sqrt(R*)
  double t_start;              ///< time of solid contact [s]
  double x_cm_start;           ///< centre-of-mass displacement at solid contact [m]
  double v_cm;                 ///< centre-of-mass velocity [m/s]
  kernels::HertzParams hertz;  ///< the contact law of this contact (edry-velocity: damping for its speed)
};
namespace contact_state {
inline constexpr int q = state::x_striker;  ///< delta^{1/4} [m^{1/4}]
inline constexpr int t = state::x_target;   ///< time [s]
}  // namespace contact_state

struct EventSpec {
  EventKind kind;
  int direction;  ///< -1: only decreasing crossings, +1: only increasing (CVodeSetRootDirection)
};

class CollisionModel {
 public:
  /// Precondition: validate(c) passed and v0 > 0. The spheres start in free flight at
  /// `start_gap` (default 1.01 h0; must exceed h0).
  CollisionModel(const Case& c, double v0, std::optional<double> start_gap = std::nullopt);

  [[nodiscard]] const Case& collision_case() const noexcept { return case_; }
  [[nodiscard]] double v0() const noexcept { return v0_; }
  [[nodiscard]] double film_thickness() const noexcept { return case_.liquid.film_thickness; }
  [[nodiscard]] double initial_kinetic_energy() const noexcept;
  /// Relative speed below which the collision counts as arrested [m/s].
  [[nodiscard]] double arrest_speed() const noexcept { return arrest_threshold(case_.solver.rtol) * v0_; }

  /// Start in free flight a little before film contact, placed so that film contact is at t = 0.
  [[nodiscard]] double initial_time() const noexcept;
  [[nodiscard]] double start_gap() const noexcept { return start_gap_; }
  [[nodiscard]] State initial_state() const noexcept;

  [[nodiscard]] double gap(std::span<const double> y) const noexcept;             ///< h [m]
  [[nodiscard]] double approach_speed(std::span<const double> y) const noexcept;  ///< v = -dh/dt

  /// h_min for the instantaneous relative speed, by the case's criterion (seed Eq. 7), raised by
  /// the effects that set a gap (roughness, ehd, barus); criterion_gap without them (the DEM).
  [[nodiscard]] double min_separation(double speed) const noexcept;
  [[nodiscard]] double criterion_gap(double speed) const noexcept;
  /// Viscous (lubrication) force by the case's law (seed Eq. 6), as the formula stands: the
  /// phases decide where the film acts (h_min < h < h0), so a trial step a rounding error past
  /// a switch sees a smooth force.
  [[nodiscard]] double viscous_force(double gap, double speed) const noexcept;
  /// The case's law alone, and with the film effects of [model.effects] (barus, cavitation).
  [[nodiscard]] double law_force(double gap, double speed) const noexcept;
  [[nodiscard]] double viscous_force_with_effects(double gap, double speed) const noexcept;
  /// Whether the viscous force acts in phase p: in the film phases; for a law that acts below
  /// h_min (washino) also there and in contact (with h_min in place of the gap), as LIGGGHTS
  /// applies it.
  [[nodiscard]] bool viscous_acts(Phase p) const noexcept;
  /// The bridge's force at gap h and speed v (capillary attraction < 0, bridge-stretch), 0 without.
  [[nodiscard]] double bridge_force(Phase p, double gap, double speed) const noexcept;
  /// Where the bridge breaks (capillary or bridge-stretch on) [m].
  [[nodiscard]] double rupture_gap() const noexcept { return rupture_gap_; }
  /// Capillary: > 0 while the pair can still escape the bridge (see the definition), in m^2/s^2.
  [[nodiscard]] double capture_margin(double gap, double speed) const noexcept;
  /// The gap at which a rebound is read: the rupture distance with a bridge, else h0 [m].
  [[nodiscard]] double readout_gap() const noexcept;
  /// Solid contact force for an overlap (Hertz or Kuwabara-Kono, clipped at zero with `limited`).
  [[nodiscard]] double contact_force(double overlap, double overlap_rate) const noexcept;
  [[nodiscard]] const kernels::HertzParams& hertz() const noexcept { return hertz_; }
  [[nodiscard]] const kernels::KuwabaraKonoParams& kuwabara_kono() const noexcept { return kuwabara_kono_; }
  /// The contact law's force, unclipped (Hertz with `hertz`'s damping, or Kuwabara-Kono).
  [[nodiscard]] double unclipped_contact_force(const kernels::HertzParams& hertz, double overlap,
                                               double overlap_rate) const noexcept;

  /// dy/dt in a phase. Never throws.
  void rhs(Phase p, std::span<const double> y, std::span<double> ydot) const noexcept;
  /// The events watched in a phase, in priority order for simultaneous roots.
  [[nodiscard]] std::span<const EventSpec> events(Phase p) const noexcept;
  /// The signed event function g(t, y); the event happens where it crosses zero.
  /// Arrest is signed by the phase's direction of motion (v - v_arrest approaching,
  /// -v - v_arrest separating), so a step that overshoots zero speed is still caught.
  [[nodiscard]] double event_value(Phase p, EventKind k, double t, std::span<const double> y) const noexcept;
  /// The rate of the switch-off function g = h - h_min(v) along the film approach,
  /// dg/dt = -v - h_min'(v) dv/dt (h_min' by a central difference in v). Where it rises through
  /// zero, g has a minimum: with a low P_gt, h_min(v) falls with the speed almost as fast as h
  /// does, and g can dip below zero and back within one integrator step (the switch-off then
  /// appears by tangency near St_c). The reference watches this rate so that no dip is stepped over.
  [[nodiscard]] double switch_off_rate(std::span<const double> y) const noexcept;

  /// The phase after event k in phase p; may change y (the instantaneous rebound).
  /// Returns Phase::finished for separation, arrest and the time limit.
  [[nodiscard]] Phase next_phase(Phase p, EventKind k, std::span<double> y) const noexcept;
  /// The contact coordinates at solid contact (time t, state y), and the conversions.
  /// (edry-velocity with `limited` damping calibrates the contact's damping here; that can throw.)
  [[nodiscard]] ContactFrame contact_frame(double t, std::span<const double> y) const;
  void to_contact_coordinates(const ContactFrame& f, double t, std::span<double> y) const noexcept;
  /// Back to time and displacements; returns t.
  double from_contact_coordinates(const ContactFrame& f, std::span<double> y) const noexcept;
  /// d/dsigma of the contact-phase state.
  void contact_rhs(const ContactFrame& f, std::span<const double> y, std::span<double> dy) const noexcept;
  /// Event functions of the contact phase in contact coordinates (contact_end, max_overlap).
  [[nodiscard]] double contact_event_value(const ContactFrame& f, EventKind k,
                                           std::span<const double> y) const noexcept;
  /// Whether phase p runs in contact coordinates (Hertz contact).
  [[nodiscard]] bool uses_contact_coordinates(Phase p) const noexcept {
    return p == Phase::contact && traits(case_.model.contact).has_contact_phase;
  }

  /// Whether entering phase p at state y switches on at once (zero-length phase), e.g. a film
  /// whose h_min is already above h0. Gives the immediate event and phase, or nothing.
  struct Immediate {
    EventKind kind;
    Phase next;
  };
  [[nodiscard]] std::optional<Immediate> immediate(Phase p, std::span<const double> y) const noexcept;

 private:
  Case case_;
  double v0_;
  double r_star_;
  double m_striker_, m_target_;
  double start_gap_;
  kernels::HertzParams hertz_;
  kernels::KuwabaraKonoParams kuwabara_kono_{};  ///< contact = kuwabara-kono: A calibrated to e_dry
  bool effects_on_;                              ///< any of [model.effects] switched on
  EffectContext effect_context_;                 ///< what the effects' hooks read
  bool viscous_below_min_;                       ///< the law acts below h_min and in contact (washino)
  bool dry_;                                     ///< the law has no force (none)
  // the bridge (capillary, bridge-stretch), fixed by the case
  double bridge_volume_ = 0.0;  ///< V = c_V pi r* h0^2 [m^3]
  double rupture_gap_ = 0.0;    ///< S_c [m]
  bool bridge_phase_ = false;   ///< a bridge that outlasts the film: bridge_recede follows separation
  double capture_e_max_ = 1.0;  ///< the largest dry restitution a contact can have
  double escape_speed2_ = 0.0;  ///< 2 W(0 -> S_c) / m*, the bridge's hold [m^2/s^2]

  /// Rabinovich's work W(S) on [0, S_c], tabulated once per case (Willett's has a closed form).
  static constexpr std::size_t capillary_work_intervals = 2000;
  std::vector<double> capillary_work_table_;
  void tabulate_capillary_work();

  /// The capillary bridge's force at `separation` in the case's form [N].
  [[nodiscard]] double capillary_force(double separation) const noexcept;
  /// Its work from contact to `separation` (Willett in closed form, Rabinovich tabulated) [J].
  [[nodiscard]] double capillary_work(double separation) const noexcept;

  /// The dry restitution at impact speed v the contact realises (contact_restitution: e_dry(v) with edry-velocity).
  [[nodiscard]] double restitution_at(double speed) const noexcept;
};

// Inline so that the fixed-step DEM loop can inline the force evaluation.
inline double CollisionModel::criterion_gap(double speed) const noexcept {
  const Model& m = case_.model;
  if (m.min_separation == MinSeparation::constant) return m.roughness;
  const double h_gt =
      kernels::glass_transition_gap(case_.liquid.viscosity, r_star_, speed, m.glass_transition_pressure);
  if (m.min_separation == MinSeparation::glass_transition) return h_gt;
  return kernels::max_criterion_gap(m.roughness, h_gt);
}

inline double CollisionModel::min_separation(double speed) const noexcept {
  const double h = criterion_gap(speed);
  // effects that set a larger gap where the film stops acting (kind gap, barus)
  return effects_on_ ? effect_gap(case_.model.effects, effect_context_, speed, h) : h;
}

inline double CollisionModel::viscous_force(double h, double v) const noexcept {
  return effects_on_ ? viscous_force_with_effects(h, v) : law_force(h, v);
}

inline double CollisionModel::law_force(double h, double v) const noexcept {
  const Liquid& l = case_.liquid;
  switch (case_.model.lubrication) {
    case Lubrication::davis: return kernels::davis_force(l.viscosity, r_star_, l.film_thickness, h, v);
    case Lubrication::reynolds: return kernels::reynolds_force(l.viscosity, r_star_, h, v);
    case Lubrication::washino: return kernels::washino_force(l.viscosity, r_star_, h, min_separation(v), v);
    case Lubrication::truncated:
      return kernels::truncated_force(l.viscosity, r_star_, case_.model.domain_radius.value_or(0.0), h, v);
    case Lubrication::none: return 0.0;
  }
  return 0.0;
}

inline double CollisionModel::unclipped_contact_force(const kernels::HertzParams& hertz, double overlap,
                                                      double overlap_rate) const noexcept {
  return case_.model.contact == ContactLaw::kuwabara_kono
             ? kernels::kuwabara_kono_force(kuwabara_kono_, overlap, overlap_rate)
             : kernels::hertz_force(hertz, overlap, overlap_rate);
}

inline double CollisionModel::contact_force(double overlap, double overlap_rate) const noexcept {
  if (overlap <= 0.0) return 0.0;
  const double f = unclipped_contact_force(hertz_, overlap, overlap_rate);
  return case_.model.damping == Damping::limited ? std::max(0.0, f) : f;
}

}  // namespace pendular
