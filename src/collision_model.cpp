#include "src/collision_model.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "src/damping_calibration.hpp"
#include "src/kernels/lubrication.hpp"
#include "src/kernels/min_separation.hpp"

namespace pendular {
namespace {

/// Overlap (as (delta/L)^{1/4}) below which the contact clock dt/dsigma bends from T to the
/// Sundman form T (delta/L)^{3/4} / blend^3; see ContactFrame.
constexpr double contact_blend = 1.0;

/// Free flight before film contact, as a fraction of h0: short, and exact for any integrator.
constexpr double pre_film_fraction = 1e-2;

constexpr EventSpec free_approach_events[] = {{EventKind::film_contact, -1}};
constexpr EventSpec film_approach_events[] = {{EventKind::switch_off, -1}, {EventKind::arrest, -1}};
constexpr EventSpec cutoff_approach_events[] = {{EventKind::solid_contact, -1}};
// a bridge can capture the pair on its way in (the arrest event then also tests for capture)
constexpr EventSpec bridge_cutoff_approach_events[] = {{EventKind::solid_contact, -1}, {EventKind::arrest, -1}};
constexpr EventSpec contact_events[] = {{EventKind::contact_end, -1}, {EventKind::max_overlap, -1}};
// a law acting below h_min (washino) in contact: a viscous force c v / h_min that can overdamp
// the rebound, so that the overlap only creeps back to zero (d(delta)/dt ~ -delta^{3/2}) and the
// contact never ends
constexpr EventSpec below_min_contact_events[] = {
    {EventKind::contact_end, -1}, {EventKind::max_overlap, -1}, {EventKind::arrest, -1}};
constexpr EventSpec cutoff_recede_events[] = {{EventKind::switch_on, +1}, {EventKind::separation, +1}};
constexpr EventSpec cutoff_recede_dry_events[] = {{EventKind::separation, +1}};
constexpr EventSpec film_recede_events[] = {{EventKind::separation, +1}, {EventKind::arrest, -1}};
constexpr EventSpec bridge_recede_events[] = {{EventKind::rupture, +1}, {EventKind::arrest, -1}};
// a bridge can pull the spheres back to rest below h_min, or below h0 with no film law
constexpr EventSpec bridge_cutoff_recede_events[] = {
    {EventKind::switch_on, +1}, {EventKind::separation, +1}, {EventKind::arrest, -1}};
constexpr EventSpec bridge_cutoff_recede_dry_events[] = {{EventKind::separation, +1}, {EventKind::arrest, -1}};
// a law acting below h_min (washino): the speed can vanish there too
constexpr EventSpec below_min_cutoff_approach_events[] = {{EventKind::solid_contact, -1}, {EventKind::arrest, -1}};
constexpr EventSpec below_min_cutoff_recede_events[] = {
    {EventKind::switch_on, +1}, {EventKind::separation, +1}, {EventKind::arrest, -1}};

}  // namespace

bool is_receding(Phase p) noexcept {
  return p == Phase::cutoff_recede || p == Phase::film_recede || p == Phase::bridge_recede;
}

double arrest_threshold(double rtol) noexcept { return std::max(arrest_fraction, 1e-2 * rtol); }

std::string_view to_string(EventKind k) {
  switch (k) {
    case EventKind::film_contact: return "film-contact";
    case EventKind::switch_off: return "switch-off";
    case EventKind::solid_contact: return "solid-contact";
    case EventKind::max_overlap: return "max-overlap";
    case EventKind::contact_end: return "contact-end";
    case EventKind::switch_on: return "switch-on";
    case EventKind::separation: return "separation";
    case EventKind::rupture: return "rupture";
    case EventKind::arrest: return "arrest";
    case EventKind::time_limit: return "time-limit";
  }
  return "?";
}

std::string_view to_string(Phase p) {
  switch (p) {
    case Phase::free_approach: return "free-approach";
    case Phase::film_approach: return "film-approach";
    case Phase::cutoff_approach: return "cutoff-approach";
    case Phase::contact: return "contact";
    case Phase::cutoff_recede: return "cutoff-recede";
    case Phase::film_recede: return "film-recede";
    case Phase::bridge_recede: return "bridge-recede";
    case Phase::finished: return "finished";
  }
  return "?";
}

CollisionModel::CollisionModel(const Case& c, double v0, std::optional<double> start_gap)
    : case_(c),
      v0_(v0),
      r_star_(reduced_radius(c)),
      m_striker_(mass(c.striker)),
      m_target_(mass(c.target)),
      start_gap_(start_gap.value_or(c.liquid.film_thickness * (1.0 + pre_film_fraction))) {
  double beta = 0.0;
  if (c.model.contact == ContactLaw::hertz) {
    beta = c.model.damping == Damping::limited ? limited_beta(c.restitution_dry)
                                               : kernels::liggghts_beta(c.restitution_dry);
  }
  hertz_ = kernels::HertzParams{effective_modulus(c), r_star_, reduced_mass(c), beta};
  if (c.model.contact == ContactLaw::kuwabara_kono) {
    // A from e_dry at the stated speed, in that speed's Hertz time (damping_calibration.hpp)
    const double K = 4.0 / 3.0 * hertz_.effective_modulus * std::sqrt(r_star_);
    const double T = std::pow(hertz_.reduced_mass / (K * std::sqrt(c.model.kuwabara_kono_speed)), 0.4);
    kuwabara_kono_ = kernels::KuwabaraKonoParams{
        hertz_.effective_modulus, r_star_,
        kuwabara_kono_dissipation(c.restitution_dry, c.model.damping == Damping::limited, T)};
  }
  effects_on_ = c.model.effects.any();
  effect_context_ = EffectContext{c.liquid.viscosity, r_star_, hertz_.effective_modulus};
  viscous_below_min_ = traits(c.model.lubrication).acts_below_min_separation;
  dry_ = !traits(c.model.lubrication).has_force;
  const Effects& e = c.model.effects;
  if (e.bridge()) {  // the bridge's constants, used by every force and event evaluation
    bridge_volume_ = kernels::bridge_volume(e.bridge_volume, r_star_, c.liquid.film_thickness);
    rupture_gap_ = kernels::rupture_distance(e.contact_angle, bridge_volume_);
    bridge_phase_ = rupture_gap_ > c.liquid.film_thickness;
    if (e.capillary > 0.0) {
      capture_e_max_ = c.restitution_dry;
      if (e.edry_velocity > 0.0) {
        capture_e_max_ =
            std::min(1.0, capture_e_max_ * (1.0 + e.edry_velocity * std::pow(e.edry_reference_speed, 0.2)));
      }
      if (e.capillary_form == CapillaryForm::rabinovich) tabulate_capillary_work();
      escape_speed2_ = 2.0 * capillary_work(rupture_gap_) / hertz_.reduced_mass;
    }
  }
}

double CollisionModel::initial_kinetic_energy() const noexcept { return 0.5 * m_striker_ * v0_ * v0_; }

double CollisionModel::initial_time() const noexcept { return -(start_gap_ - film_thickness()) / v0_; }

State CollisionModel::initial_state() const noexcept {
  State y{};
  y[state::v_striker] = v0_;
  return y;
}

double CollisionModel::gap(std::span<const double> y) const noexcept {
  return start_gap_ + (y[state::x_target] - y[state::x_striker]);
}

double CollisionModel::approach_speed(std::span<const double> y) const noexcept {
  return y[state::v_striker] - y[state::v_target];
}

double CollisionModel::viscous_force_with_effects(double h, double v) const noexcept {
  const Effects& e = case_.model.effects;
  double f = law_force(h, v);
  for_each_effect_spec([&]<std::size_t I>() {  // the film effects in row order (barus first)
    constexpr const EffectSpec& spec = effect_specs[I];
    if constexpr (spec.film != nullptr) {
      const double strength = e.*spec.value;
      if (strength > 0.0) f = spec.film(effect_context_, strength, h, v, f);
    }
  });
  return f;
}

double CollisionModel::capillary_force(double separation) const noexcept {
  const Effects& e = case_.model.effects;
  const auto force =
      e.capillary_form == CapillaryForm::willett ? kernels::capillary_force : kernels::capillary_force_rabinovich;
  return force(e.capillary, case_.liquid.surface_tension, e.contact_angle, r_star_, bridge_volume_, separation);
}

void CollisionModel::tabulate_capillary_work() {
  // composite Simpson on capillary_work_intervals equal steps to S_c (the force is smooth there),
  // accumulated; linear interpolation between the nodes
  const std::size_t n = capillary_work_intervals;
  const double step = rupture_gap_ / static_cast<double>(n);
  capillary_work_table_.assign(n + 1, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    const double a = step * static_cast<double>(i);
    capillary_work_table_[i + 1] =
        capillary_work_table_[i] +
        step / 6.0 * (capillary_force(a) + 4.0 * capillary_force(a + 0.5 * step) + capillary_force(a + step));
  }
}

double CollisionModel::capillary_work(double separation) const noexcept {
  const Effects& e = case_.model.effects;
  if (e.capillary_form == CapillaryForm::rabinovich) {
    const double x =
        std::clamp(separation, 0.0, rupture_gap_) / rupture_gap_ * static_cast<double>(capillary_work_intervals);
    const auto i = std::min(static_cast<std::size_t>(x), capillary_work_intervals - 1);
    const double f = x - static_cast<double>(i);
    return (1.0 - f) * capillary_work_table_[i] + f * capillary_work_table_[i + 1];
  }
  return kernels::capillary_work(e.capillary, case_.liquid.surface_tension, e.contact_angle, r_star_, bridge_volume_,
                                 separation);
}

double CollisionModel::capture_margin(double h, double v) const noexcept {
  // Even with no loss but the dry restitution, the pair reaches contact with at most
  // v^2 + 2 W(h -> 0) / m* and leaves with e_max^2 of that; it escapes only if that exceeds the
  // 2 W(0 -> S_c) / m* the bridge takes back. Negative: captured for certain (a creeping approach
  // against the film would otherwise take ~1 s of model time to say so).
  return capture_e_max_ * capture_e_max_ * (v * v + 2.0 * capillary_work(h) / hertz_.reduced_mass) - escape_speed2_;
}

double CollisionModel::readout_gap() const noexcept { return bridge_phase_ ? rupture_gap_ : film_thickness(); }

double CollisionModel::bridge_force(Phase p, double h, double v) const noexcept {
  const Effects& e = case_.model.effects;
  if (!e.bridge() || p == Phase::free_approach || p == Phase::finished) return 0.0;
  double f = 0.0;
  if (e.capillary > 0.0) {
    f -= capillary_force(h);
  }
  if (p == Phase::bridge_recede && e.bridge_stretch > 0.0) {
    f += kernels::bridge_viscous_force(e.bridge_stretch, case_.liquid.viscosity, r_star_, bridge_volume_, h, v);
  }
  return f;
}

bool CollisionModel::viscous_acts(Phase p) const noexcept {
  if (dry_) return false;
  if (viscous_below_min_) return p != Phase::free_approach && p != Phase::bridge_recede && p != Phase::finished;
  return p == Phase::film_approach || p == Phase::film_recede;
}

void CollisionModel::rhs(Phase p, std::span<const double> y, std::span<double> ydot) const noexcept {
  const double h = gap(y);
  const double v = approach_speed(y);
  double f_visc = 0.0;
  double f_contact = 0.0;
  if (viscous_acts(p)) f_visc = viscous_force(h, v);
  if (effects_on_) f_visc += bridge_force(p, h, v);  // the film's work: viscous and capillary
  if (p == Phase::contact) {
    // Trial steps can overshoot the end of contact slightly: no force at negative overlap.
    f_contact = contact_force(-h, v);
  }
  const double f = f_visc + f_contact;  // pushes the spheres apart
  ydot[state::x_striker] = y[state::v_striker];
  ydot[state::x_target] = y[state::v_target];
  ydot[state::v_striker] = -f / m_striker_;
  ydot[state::v_target] = f / m_target_;
  ydot[state::viscous_work] = f_visc * v;
  ydot[state::contact_work] = f_contact * v;
}

std::span<const EventSpec> CollisionModel::events(Phase p) const noexcept {
  switch (p) {
    case Phase::free_approach: return free_approach_events;
    case Phase::film_approach: return film_approach_events;
    case Phase::cutoff_approach:
      if (viscous_below_min_) return below_min_cutoff_approach_events;
      if (case_.model.effects.capillary > 0.0) return bridge_cutoff_approach_events;
      return cutoff_approach_events;
    case Phase::contact:
      if (viscous_below_min_) return below_min_contact_events;
      return contact_events;
    case Phase::cutoff_recede:
      if (case_.model.effects.bridge() && !viscous_below_min_) {
        if (dry_) return bridge_cutoff_recede_dry_events;
        return bridge_cutoff_recede_events;
      }
      if (dry_) return cutoff_recede_dry_events;
      if (viscous_below_min_) return below_min_cutoff_recede_events;
      return cutoff_recede_events;
    case Phase::film_recede: return film_recede_events;
    case Phase::bridge_recede: return bridge_recede_events;
    case Phase::finished: return {};
  }
  return {};
}

double CollisionModel::event_value(Phase p, EventKind k, double t, std::span<const double> y) const noexcept {
  const double h = gap(y);
  const double v = approach_speed(y);
  switch (k) {
    case EventKind::film_contact: return h - film_thickness();
    case EventKind::switch_off: return h - min_separation(v);
    case EventKind::solid_contact: return h;
    case EventKind::max_overlap: return v;
    case EventKind::contact_end:
      // Unclipped Hertz: the contact lasts while the spheres overlap. Clipped: it ends when the
      // force reaches zero (it cannot turn positive again, see README); before that, at the
      // start of contact, the force is positive.
      if (case_.model.damping == Damping::limited && traits(case_.model.contact).has_contact_phase) {
        return h < 0.0 ? unclipped_contact_force(hertz_, -h, v) : h;
      }
      return -h;
    case EventKind::switch_on: return h - min_separation(v);
    case EventKind::separation: return h - film_thickness();
    case EventKind::rupture: return h - rupture_gap_;
    // in contact: -v - v_arrest falls through zero only when a receding overlap stalls
    case EventKind::arrest: {
      const double stall = (is_receding(p) || p == Phase::contact ? -v : v) - arrest_speed();
      if (case_.model.effects.capillary > 0.0 && (p == Phase::film_approach || p == Phase::cutoff_approach)) {
        return std::min(stall, capture_margin(h, v));
      }
      return stall;
    }
    case EventKind::time_limit:
      return case_.model.time_limit ? *case_.model.time_limit - t : std::numeric_limits<double>::infinity();
  }
  return 1.0;
}

double CollisionModel::switch_off_rate(std::span<const double> y) const noexcept {
  State rate{};
  rhs(Phase::film_approach, y, rate);
  const double v = approach_speed(y), dv_dt = approach_speed(rate);
  const double dv = 1e-6 * std::max(std::abs(v), 1e-9 * v0_);
  const double slope =
      (min_separation(v + dv) - min_separation(std::max(v - dv, 0.0))) / (v + dv - std::max(v - dv, 0.0));
  return -v - slope * dv_dt;
}

Phase CollisionModel::next_phase(Phase p, EventKind k, std::span<double> y) const noexcept {
  switch (k) {
    case EventKind::film_contact: {
      const Effects& e = case_.model.effects;
      if (e.liquid_inertia > 0.0) {
        // the liquid of the wetted cap takes its momentum: the relative speed drops, the
        // centre of mass of the spheres keeps its share
        const double keep = 1.0 - kernels::film_entry_loss(e.liquid_inertia, case_.liquid.density, r_star_,
                                                           case_.liquid.film_thickness, hertz_.reduced_mass);
        const double m_total = m_striker_ + m_target_;
        const double v_cm = (m_striker_ * y[state::v_striker] + m_target_ * y[state::v_target]) / m_total;
        const double v = approach_speed(y);
        y[state::v_striker] = v_cm + (y[state::v_striker] - v_cm) * keep;
        y[state::v_target] = v_cm + (y[state::v_target] - v_cm) * keep;
        // the kinetic energy handed to the liquid, booked as the film's work
        y[state::viscous_work] += 0.5 * hertz_.reduced_mass * v * v * (1.0 - keep * keep);
      }
      return Phase::film_approach;
    }
    case EventKind::switch_off: return Phase::cutoff_approach;
    case EventKind::solid_contact: {
      if (traits(case_.model.contact).has_contact_phase) return Phase::contact;
      // Instantaneous rebound: momentum conserved, relative velocity reversed and scaled.
      const double v = approach_speed(y);
      const double v_after = kernels::instantaneous_rebound(restitution_at(v), v);
      const double m_total = m_striker_ + m_target_;
      const double v_cm = (m_striker_ * y[state::v_striker] + m_target_ * y[state::v_target]) / m_total;
      y[state::v_striker] = v_cm + v_after * m_target_ / m_total;
      y[state::v_target] = v_cm - v_after * m_striker_ / m_total;
      const double m_red = m_striker_ * m_target_ / m_total;
      y[state::contact_work] += 0.5 * m_red * (v * v - v_after * v_after);
      return Phase::cutoff_recede;
    }
    case EventKind::max_overlap: return p;
    case EventKind::contact_end: return Phase::cutoff_recede;
    case EventKind::switch_on: return Phase::film_recede;
    case EventKind::separation: return bridge_phase_ ? Phase::bridge_recede : Phase::finished;
    case EventKind::rupture:
    case EventKind::arrest:
    case EventKind::time_limit: return Phase::finished;
  }
  return Phase::finished;
}

double CollisionModel::restitution_at(double speed) const noexcept { return contact_restitution(case_, speed); }

ContactFrame CollisionModel::contact_frame(double t, std::span<const double> y) const {
  const double v = std::abs(approach_speed(y));
  const double K = 4.0 / 3.0 * hertz_.effective_modulus * std::sqrt(hertz_.reduced_radius);
  const double T = std::pow(hertz_.reduced_mass / (K * std::sqrt(v)), 0.4);
  const double m_total = m_striker_ + m_target_;
  kernels::HertzParams law = hertz_;
  if (case_.model.effects.edry_velocity > 0.0) {
    const double e = restitution_at(v);
    law.beta = case_.model.damping == Damping::limited ? limited_beta(e) : kernels::liggghts_beta(e);
  }
  return ContactFrame{v * T,
                      T,
                      t,
                      (m_striker_ * y[state::x_striker] + m_target_ * y[state::x_target]) / m_total,
                      (m_striker_ * y[state::v_striker] + m_target_ * y[state::v_target]) / m_total,
                      law};
}

void CollisionModel::to_contact_coordinates(const ContactFrame& /*f*/, double t, std::span<double> y) const noexcept {
  const double overlap = std::max(0.0, -gap(y));
  y[contact_state::q] = std::pow(overlap, 0.25);
  y[contact_state::t] = t;
}

double CollisionModel::from_contact_coordinates(const ContactFrame& f, std::span<double> y) const noexcept {
  const double t = y[contact_state::t];
  const double q = y[contact_state::q];
  const double separation = -(q * q * q * q) * (q < 0.0 ? -1.0 : 1.0) - start_gap_;  // x_j - x_i
  const double m_total = m_striker_ + m_target_;
  const double x_cm = f.x_cm_start + f.v_cm * (t - f.t_start);
  y[state::x_striker] = x_cm - separation * m_target_ / m_total;
  y[state::x_target] = x_cm + separation * m_striker_ / m_total;
  return t;
}

void CollisionModel::contact_rhs(const ContactFrame& f, std::span<const double> y,
                                 std::span<double> dy) const noexcept {
  const double q = y[contact_state::q];
  const double v = approach_speed(y);
  const double r = std::abs(q) / std::pow(f.length, 0.25);  // |q| in units of L^{1/4}
  const double r3 = r * r * r;
  const double blend = 1.0 / (r3 + contact_blend * contact_blend * contact_blend);
  const double dt = f.time * r3 * blend;  // |q|: a trial step past q = 0 keeps time moving on
  // Unclipped even in `limited` mode: the phase ends where the force reaches zero, and a trial
  // step past that end must see a smooth force.
  const double overlap = q > 0.0 ? q * q * q * q : 0.0;
  const double f_contact = q > 0.0 ? unclipped_contact_force(f.hertz, overlap, v) : 0.0;
  double f_visc = viscous_acts(Phase::contact) ? viscous_force(-overlap, v) : 0.0;
  if (effects_on_) f_visc += bridge_force(Phase::contact, -overlap, v);
  const double force = f_contact + f_visc;
  dy[contact_state::q] = 0.25 * v * f.time / std::pow(f.length, 0.75) * blend;
  dy[contact_state::t] = dt;
  dy[state::v_striker] = -force / m_striker_ * dt;
  dy[state::v_target] = force / m_target_ * dt;
  dy[state::viscous_work] = f_visc * v * dt;
  dy[state::contact_work] = f_contact * v * dt;
}

double CollisionModel::contact_event_value(const ContactFrame& f, EventKind k,
                                           std::span<const double> y) const noexcept {
  const double q = y[contact_state::q];
  const double v = approach_speed(y);
  if (k == EventKind::max_overlap) return v;
  if (k == EventKind::arrest) return -v - arrest_speed();
  // contact_end: the overlap back to zero (q = 0), or, clipped, the force back to zero; F/q
  // (Kuwabara-Kono: F/q^2) is smooth and starts positive (gamma_0 v, 3/2 K A v).
  if (case_.model.damping == Damping::limited) {
    const double scale = case_.model.contact == ContactLaw::kuwabara_kono ? q * q : q;
    return q > 0.0 ? unclipped_contact_force(f.hertz, q * q * q * q, v) / scale : v;
  }
  return q;
}

std::optional<CollisionModel::Immediate> CollisionModel::immediate(Phase p, std::span<const double> y) const noexcept {
  const bool dry = dry_;
  const double h = gap(y);
  const double v = approach_speed(y);
  if (p == Phase::film_approach && (dry || h <= min_separation(v))) {
    return Immediate{EventKind::switch_off, Phase::cutoff_approach};
  }
  if (p == Phase::cutoff_recede && !dry && h >= min_separation(v)) {
    return Immediate{EventKind::switch_on, Phase::film_recede};
  }
  if (p == Phase::film_recede && h >= film_thickness()) {
    return Immediate{EventKind::separation, bridge_phase_ ? Phase::bridge_recede : Phase::finished};
  }
  for (const EventSpec& ev : events(p)) {  // entering a film phase already at rest
    if (p != Phase::contact && ev.kind == EventKind::arrest && event_value(p, EventKind::arrest, 0.0, y) <= 0.0) {
      return Immediate{EventKind::arrest, Phase::finished};
    }
  }
  return std::nullopt;
}

}  // namespace pendular
