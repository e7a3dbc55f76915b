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

  double truncation;  ///< A = R_d^2/(2 r* h0) for the truncated law
  [[nodiscard]] double I(double u) const { return film_integral(law, u, truncation); }
  /// Approach speed after a viscous phase from u = 1 down to u.
  [[nodiscard]] double approach_speed(double u) const { return 1.0 - I(u) / St; }
  [[nodiscard]] double min_separation(double speed) const {
    const double gt = gt_scale * std::sqrt(std::abs(speed));
    switch (criterion) {
      case MinSeparation::constant: return roughness;
      case MinSeparation::glass_transition: return gt;
      case MinSeparation::max: return kernels::max_criterion_gap(roughness, gt);
    }
    return gt;
  }
};

/// Where the approach stops, I(u) = St, solved in s = ln u (u can be astronomically small).
double stopping_gap(const Dimensionless& d) {
  if (d.law == Lubrication::none) return 0.0;
  // I(e^s) > -s - 1.08, so I - St > 0 at s = -St - 10; below s = -700 e^s underflows, and a
  // stopping gap under e^-700 h0 is zero for every purpose here
  const double s_lo = -d.St - 10.0;
  if (s_lo < -700.0) return d.I(std::exp(-700.0)) < d.St ? 0.0 : std::exp(-700.0);
  const double s = gsl::brent_root([&](double x) { return d.I(std::exp(x)) - d.St; }, s_lo, 0.0, 0.0, 1e-14,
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

/// First u below 1 where u = h_gt(V(u))/h0 while approaching, i.e. F(u) = u^2 - g^2 V(u)
/// turns negative; F > 0 at u = 1 and at u_stop. Scans a geometric grid in u - u_stop for the
/// first sign change (then Brent); if there is none, a negative dip narrower than the grid may
/// hide at a local minimum of the grid values, so each one, from u = 1 down, is refined by
/// Brent minimisation before the approach is declared arrested.
std::optional<double> glass_transition_switch_off(const Dimensionless& d, double u_stop) {
  auto F = [&](double u) { return u * u - d.gt_scale * d.gt_scale * d.approach_speed(u); };
  const int points = 4000;
  const double ratio = std::pow(1e-15, 1.0 / points);
  std::vector<double> us = {1.0}, fs = {F(1.0)};
  double dist = 1.0 - u_stop;
  for (int k = 1; k <= points; ++k) {
    dist *= ratio;
    const double u = u_stop + dist;
    const double f = F(u);
    if (f <= 0.0) {
      return gsl::brent_root(F, u, us.back(), 0.0, 1e-14, "closed form: glass-transition switch-off");
    }
    us.push_back(u);
    fs.push_back(f);
  }
  for (std::size_t k = 1; k + 1 < us.size(); ++k) {
    if (!(fs[k] < fs[k - 1] && fs[k] < fs[k + 1])) continue;
    const double u_min = minimise(F, us[k + 1], us[k], us[k - 1]);
    if (F(u_min) <= 0.0) {
      return gsl::brent_root(F, u_min, us[k - 1], 0.0, 1e-14, "closed form: glass-transition switch-off");
    }
  }
  return std::nullopt;
}

/// u where the receding speed W(u) = W_out - (I(u_out) - I(u))/St reaches zero.
double receding_arrest_gap(const Dimensionless& d, double u_out, double w_out) {
  const double target = d.I(u_out) - d.St * w_out;  // I(u_arr) = target, I decreasing in u
  return gsl::brent_root([&](double u) { return d.I(u) - target; }, u_out, 1.0, 0.0, 1e-14,
                         "closed form: receding arrest gap");
}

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
  const Dimensionless d{
      c.model.lubrication,
      c.model.min_separation,
      stokes_number(c, v0),
      c.model.roughness / h0,
      kernels::glass_transition_gap(c.liquid.viscosity, r_star, v0, c.model.glass_transition_pressure) / h0,
      R_d * R_d / (2.0 * r_star * h0)};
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
  if (d.law == Lubrication::none || d.min_separation(1.0) >= 1.0) {
    u_in = 1.0;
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
    out.signed_outcome = signed_outcome_of(false, 0.0, true, u_stop * h0, h0);
    out.energy.viscous_work = ke_rel0;
  } else {
    const double v_in = d.approach_speed(*u_in);
    event(EventKind::switch_off, *u_in, v_in);
    event(EventKind::solid_contact, 0.0, v_in);
    const double w_out = contact_restitution(c, v_in * v0) * v_in;  // receding speed after contact
    event(EventKind::contact_end, 0.0, -w_out);
    out.closest_gap = *u_in * h0;
    out.energy.contact_work = 0.5 * reduced * v0 * v0 * (v_in * v_in - w_out * w_out);
    const double u_out = d.law == Lubrication::none ? 1.0 : std::min(1.0, d.min_separation(w_out));
    if (u_out < 1.0) event(EventKind::switch_on, u_out, -w_out);
    const double e = w_out - d.I(u_out) / d.St;
    if (e > 0.0) {
      out.rebound = true;
      out.e = e;
      relative_end = -e;
      event(EventKind::separation, 1.0, -e);
      out.gap_final = h0;
      out.signed_outcome = e;
    } else {
      const double u_arr = receding_arrest_gap(d, u_out, w_out);
      event(EventKind::arrest, u_arr, 0.0);
      out.gap_final = u_arr * h0;
      out.signed_outcome = signed_outcome_of(false, 0.0, false, u_arr * h0, h0);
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
