#include "reference/closed_form.hpp"

#include <cmath>
#include <limits>
#include <optional>

#include <memory>
#include <vector>

#include <gsl/gsl_min.h>

#include "src/capabilities.hpp"
#include "src/damping_calibration.hpp"
#include "pendular/errors.hpp"
#include "src/gsl_raii.hpp"
#include "src/effects.hpp"
#include "src/kernels/effects.hpp"
#include "src/kernels/lubrication.hpp"
#include "src/kernels/min_separation.hpp"

namespace pendular {
namespace {

constexpr double nan = std::numeric_limits<double>::quiet_NaN();

/// The case in the dimensionless variables u = h/h0 and V = v/v0.
struct Dimensionless {
  Lubrication law;
  MinSeparation criterion;
  double St;
  double roughness;  ///< Ra / h0
  double gt_scale;   ///< h_gt(v0) / h0, so that h_gt(V v0)/h0 = gt_scale sqrt(V)

  double truncation;   ///< A = R_d^2/(2 r* h0) for the truncated law
  double entry = 1.0;  ///< V just inside the film (below 1 with liquid-inertia)
  /// The effects that set a gap (roughness, ehd), or nullptr: h_min is then max(criterion, them).
  const Effects* gap_effects = nullptr;
  EffectContext context{};
  double v0 = 0.0, h0 = 0.0;  ///< [m/s], [m], for the gap effects' kernels

  [[nodiscard]] double I(double u) const { return film_integral(law, u, truncation); }
  /// Approach speed after a viscous phase from u = 1 down to u.
  [[nodiscard]] double approach_speed(double u) const { return entry - I(u) / St; }
  [[nodiscard]] double criterion_gap(double speed) const {
    const double gt = gt_scale * std::sqrt(std::abs(speed));
    switch (criterion) {
      case MinSeparation::constant: return roughness;
      case MinSeparation::glass_transition: return gt;
      case MinSeparation::max: return kernels::max_criterion_gap(roughness, gt);
    }
    return gt;
  }
  [[nodiscard]] double min_separation(double speed) const {
    const double u = criterion_gap(speed);
    return gap_effects ? effect_gap(*gap_effects, context, speed * v0, u * h0) / h0 : u;
  }
};

/// Where the approach stops, I(u) = St V_entry, solved in s = ln u (u can be astronomically small).
double stopping_gap(const Dimensionless& d) {
  if (d.law == Lubrication::none) return 0.0;
  // I(e^s) > -s - 1.08, so I - St > 0 at s = -St - 10; below s = -700 e^s underflows, and a
  // stopping gap under e^-700 h0 is zero for every purpose here
  const double reach = d.St * d.entry;  // I(u_stop) = St V_entry
  const double s_lo = -reach - 10.0;
  if (s_lo < -700.0) return d.I(std::exp(-700.0)) < reach ? 0.0 : std::exp(-700.0);
  const double s = gsl::brent_root([&](double x) { return d.I(std::exp(x)) - reach; }, s_lo, 0.0, 0.0, 1e-14,
                                   "closed form: stopping gap");
  return std::exp(s);
}

/// Brent minimisation of F on [lo, hi] from an interior guess with F(guess) below both ends.
template <class Fn>
double minimise(Fn& F, double lo, double guess, double hi) {
  struct MinimizerDeleter {
    void operator()(gsl_min_fminimizer* m) const noexcept { gsl_min_fminimizer_free(m); }
  };
  gsl_function fn;
  fn.function = [](double x, void* p) { return (*static_cast<Fn*>(p))(x); };
  fn.params = &F;
  std::unique_ptr<gsl_min_fminimizer, MinimizerDeleter> m(gsl_min_fminimizer_alloc(gsl_min_fminimizer_brent));
  gsl::check(gsl_min_fminimizer_set(m.get(), &fn, guess, lo, hi), "closed form: switch-off minimum");
  for (int it = 0; it < 200; ++it) {
    gsl::check(gsl_min_fminimizer_iterate(m.get()), "closed form: switch-off minimum");
    if (gsl_min_test_interval(gsl_min_fminimizer_x_lower(m.get()), gsl_min_fminimizer_x_upper(m.get()), 0.0, 1e-14) ==
        GSL_SUCCESS) {
      break;
    }
  }
  return gsl_min_fminimizer_x_minimum(m.get());
}

/// First u below 1 where F(u), positive at u = 1 and at u_stop, turns negative: the switch-off
/// of a speed-dependent h_min while approaching. Scans a geometric grid in u - u_stop for the
/// first sign change (then Brent); if there is none, a negative dip narrower than the grid may
/// hide at a local minimum of the grid values, so each one, from u = 1 down, is refined by
/// Brent minimisation before the approach is declared arrested.
template <class Fn>
std::optional<double> first_switch_off(Fn F, double u_stop) {
  const int points = 4000;
  const double ratio = std::pow(1e-15, 1.0 / points);
  std::vector<double> us = {1.0}, fs = {F(1.0)};
  double dist = 1.0 - u_stop;
  for (int k = 1; k <= points; ++k) {
    dist *= ratio;
    const double u = u_stop + dist;
    const double f = F(u);
    if (f <= 0.0) {
      return gsl::brent_root(F, u, us.back(), 0.0, 1e-14, "closed form: switch-off");
    }
    us.push_back(u);
    fs.push_back(f);
  }
  for (std::size_t k = 1; k + 1 < us.size(); ++k) {
    if (!(fs[k] < fs[k - 1] && fs[k] < fs[k + 1])) continue;
    const double u_min = minimise(F, us[k + 1], us[k], us[k - 1]);
    if (F(u_min) <= 0.0) return gsl::brent_root(F, u_min, us[k - 1], 0.0, 1e-14, "closed form: switch-off");
  }
  return std::nullopt;
}

/// The glass-transition switch-off, u = h_gt(V(u))/h0: F(u) = u^2 - g^2 V(u).
std::optional<double> glass_transition_switch_off(const Dimensionless& d, double u_stop) {
  return first_switch_off([&](double u) { return u * u - d.gt_scale * d.gt_scale * d.approach_speed(u); }, u_stop);
}

/// u where the receding speed W(u) = W_out - (I(u_out) - I(u))/St reaches zero.
double receding_arrest_gap(const Dimensionless& d, double u_out, double w_out) {
  const double target = d.I(u_out) - d.St * w_out;  // I(u_arr) = target, I decreasing in u
  return gsl::brent_root([&](double u) { return d.I(u) - target; }, u_out, 1.0, 0.0, 1e-14,
                         "closed form: receding arrest gap");
}

/// Past the film with bridge-stretch: the stretched bridge's drag F = k(S) v
/// (kernels::bridge_viscous_force) is linear in v, so m* dv/dh = k(h) and the receding speed
/// falls by D(u) = h0 / (m* v0) int_1^u k(s h0) ds from the film's exit to u = S/h0 (GSL QAG).
struct BridgeDrag {
  double strength, viscosity, reduced_radius, volume, h0, scale;  ///< scale = h0 / (m* v0)
  double u_rupture;                                               ///< S_c / h0

  [[nodiscard]] double loss(double u) const {
    auto k = [&](double s) {
      return kernels::bridge_viscous_force(strength, viscosity, reduced_radius, volume, s * h0, 1.0);
    };
    return scale * gsl::integrate(k, 1.0, u, 0.0, 1e-13, "closed form: bridge drag");
  }
};

}  // namespace

double film_integral(Lubrication law, double u, double truncation) {
  switch (law) {
    case Lubrication::davis: return kernels::davis_integral(u);
    case Lubrication::reynolds: return kernels::reynolds_integral(u);
    case Lubrication::truncated: return kernels::truncated_integral(u, truncation);
    case Lubrication::washino: throw InputError("the washino law has no film integral (its force acts in contact)");
    case Lubrication::none: return 0.0;
  }
  return 0.0;
}

Outcome solve_closed_form(const Case& c, double v0) {
  require_supported(c, SolverKind::closed_form);
  const double h0 = c.liquid.film_thickness;
  const double r_star = reduced_radius(c);
  const double R_d = c.model.domain_radius.value_or(0.0);
  const Effects& fx = c.model.effects;
  Dimensionless d{c.model.lubrication,
                  c.model.min_separation,
                  stokes_number(c, v0),
                  c.model.roughness / h0,
                  kernels::glass_transition_gap(c.liquid.viscosity, r_star, v0, c.model.glass_transition_pressure) / h0,
                  R_d * R_d / (2.0 * r_star * h0)};
  if (fx.any()) {  // the effects the closed form carries (require_supported checked)
    d.entry = 1.0 - kernels::film_entry_loss(fx.liquid_inertia, c.liquid.density, r_star, h0, reduced_mass(c));
    d.gap_effects = &fx;
    d.context = EffectContext{c.liquid.viscosity, r_star, effective_modulus(c)};
    d.v0 = v0;
    d.h0 = h0;
  }
  // bridge-stretch: its drag from h0 to the rupture distance, where e is then read
  std::optional<BridgeDrag> bridge;
  if (fx.bridge_stretch > 0.0) {
    const double volume = kernels::bridge_volume(fx.bridge_volume, r_star, h0);
    const double rupture = kernels::rupture_distance(fx.contact_angle, volume);
    if (rupture > h0) {
      bridge = BridgeDrag{fx.bridge_stretch,           c.liquid.viscosity, r_star, volume, h0,
                          h0 / (reduced_mass(c) * v0), rupture / h0};
    }
  }
  const double readout_gap = bridge ? bridge->u_rupture * h0 : h0;  // the signed outcome's measure
  Outcome out;
  out.v0 = v0;
  out.St = d.St;
  out.Ca = capillary_number(c, v0);
  out.contact_duration = nan;
  out.max_overlap = nan;
  out.t_final = nan;
  auto event = [&](EventKind k, double u, double speed) { out.events.push_back({k, nan, u * h0, speed * v0}); };
  event(EventKind::film_contact, 1.0, 1.0);

  // Approach: switch-off at the first u below 1 where u = h_min(V(u)) / h0.
  const double u_stop = stopping_gap(d);
  std::optional<double> u_in;
  if (d.law == Lubrication::none || d.min_separation(d.entry) >= 1.0) {
    u_in = 1.0;
  } else if (d.gap_effects) {
    u_in = first_switch_off([&](double u) { return u - d.min_separation(d.approach_speed(u)); }, u_stop);
  } else {
    if (d.criterion != MinSeparation::glass_transition && d.roughness > u_stop) u_in = d.roughness;
    if (d.criterion != MinSeparation::constant) {
      if (auto u_gt = glass_transition_switch_off(d, u_stop)) u_in = std::max(u_in.value_or(0.0), *u_gt);
    }
  }
  const double reduced = reduced_mass(c);
  const double ke_rel0 = 0.5 * reduced * v0 * v0;  // KE of the relative motion; the rest is conserved
  double relative_end = 0.0;                       // approach speed at the end / v0
  if (!u_in) {
    event(EventKind::arrest, u_stop, 0.0);
    out.closest_gap = u_stop * h0;
    out.gap_final = u_stop * h0;
    out.signed_outcome = signed_outcome_of(false, 0.0, true, u_stop * h0, readout_gap);
    out.energy.viscous_work = ke_rel0;
  } else {
    const double v_in = d.approach_speed(*u_in);
    event(EventKind::switch_off, *u_in, v_in);
    event(EventKind::solid_contact, 0.0, v_in);
    // the dry restitution the contact realises at the speed of solid contact
    const double w_out = contact_restitution(c, v_in * v0) * v_in;  // receding speed after contact
    event(EventKind::contact_end, 0.0, -w_out);
    out.closest_gap = *u_in * h0;
    out.energy.contact_work = 0.5 * reduced * v0 * v0 * (v_in * v_in - w_out * w_out);
    const double u_out = d.law == Lubrication::none ? 1.0 : std::min(1.0, d.min_separation(w_out));
    if (u_out < 1.0) event(EventKind::switch_on, u_out, -w_out);
    const double e_film = w_out - d.I(u_out) / d.St;  // receding speed at h0
    double e = e_film;
    if (e_film > 0.0) event(EventKind::separation, 1.0, -e_film);
    if (e_film > 0.0 && bridge) e = e_film - bridge->loss(bridge->u_rupture);
    if (e > 0.0) {
      out.rebound = true;
      out.e = e;
      relative_end = -e;
      const double u_end = bridge ? bridge->u_rupture : 1.0;
      if (bridge) event(EventKind::rupture, u_end, -e);
      out.gap_final = u_end * h0;
      out.signed_outcome = e;
    } else {
      const double u_arr = e_film > 0.0 ? gsl::brent_root([&](double u) { return bridge->loss(u) - e_film; }, 1.0,
                                                          bridge->u_rupture, 0.0, 1e-14, "closed form: bridge arrest")
                                        : receding_arrest_gap(d, u_out, w_out);
      event(EventKind::arrest, u_arr, 0.0);
      out.gap_final = u_arr * h0;
      out.signed_outcome = signed_outcome_of(false, 0.0, false, u_arr * h0, readout_gap);
    }
    out.energy.viscous_work = ke_rel0 * (1.0 - v_in * v_in + w_out * w_out - relative_end * relative_end);
  }
  // Final velocities from momentum conservation and the relative speed at the end.
  const double m_i = mass(c.striker), m_j = mass(c.target);
  const double v_cm = m_i * v0 / (m_i + m_j);
  const double v_rel = relative_end * v0;  // approach speed v_i - v_j
  out.v_striker_final = v_cm + v_rel * m_j / (m_i + m_j);
  out.v_target_final = v_cm - v_rel * m_i / (m_i + m_j);
  out.energy.initial_kinetic = 0.5 * m_i * v0 * v0;
  out.energy.final_kinetic =
      0.5 * m_i * out.v_striker_final * out.v_striker_final + 0.5 * m_j * out.v_target_final * out.v_target_final;
  return out;
}

}  // namespace pendular
