#include "dem/dem.hpp"

#include <cmath>
#include <limits>

#include "src/capabilities.hpp"
#include "src/collision_model.hpp"
#include "src/errors.hpp"

#include <fmt/format.h>
#include "src/kernels/contact.hpp"

namespace pendular {
namespace {

constexpr double nan = std::numeric_limits<double>::quiet_NaN();

/// Arrest threshold of the DEM, as a fraction of v0. At fixed steps the kick lambda dt v of a
/// decaying film falls under the rounding of the sphere velocities (ulp ~ 1e-17 m/s) once v is
/// about 1e-12 m/s at dt = 1e-8 s, so the reference's 1e-12 v0 may never be reached; any exit
/// speed below this threshold is under the DEM's own accuracy.
constexpr double dem_arrest_fraction = 1e-9;

/// Whole steps of free flight before film contact; the extra half step puts film contact in
/// the middle of a step, where no rounding of the gap can move it to a neighbouring step.
constexpr double dem_free_steps = 100.0;

/// The two spheres as the integrator sees them.
struct Pair {
  double xi, xj, vi, vj;
};

/// What every DEM run reports, filled in as it goes.
struct Recorder {
  Outcome& out;
  const CollisionModel& model;
  double t_contact = nan;

  void event(EventKind k, double t, const Pair& p) {
    const double h = model.gap(std::array{p.xi, p.xj, p.vi, p.vj, 0.0, 0.0});
    out.events.push_back({k, t, h, p.vi - p.vj});
    if (k == EventKind::solid_contact) t_contact = t;
    if (k == EventKind::contact_end) out.contact_duration = t - t_contact;
    if (k == EventKind::switch_off && std::isnan(out.closest_gap)) out.closest_gap = h;
  }
};

State as_state(const Pair& p) { return {p.xi, p.xj, p.vi, p.vj, 0.0, 0.0}; }

void finish(Outcome& out, const CollisionModel& model, const Pair& p, double t, bool rebound, double e,
            bool approaching) {
  const Case& c = model.collision_case();
  out.rebound = rebound;
  out.e = e;
  out.t_final = t;
  out.gap_final = model.gap(as_state(p));
  out.v_striker_final = p.vi;
  out.v_target_final = p.vj;
  out.signed_outcome = signed_outcome_of(rebound, e, approaching, out.gap_final, c.liquid.film_thickness);
  const double m_i = mass(c.striker), m_j = mass(c.target);
  out.energy.initial_kinetic = model.initial_kinetic_energy();
  out.energy.final_kinetic = 0.5 * m_i * p.vi * p.vi + 0.5 * m_j * p.vj * p.vj;
  out.energy.viscous_work = nan;  // the DEM keeps no work integrals
  out.energy.contact_work = nan;
  if (std::isnan(out.closest_gap)) out.closest_gap = out.gap_final;
}

/// The force as LIGGGHTS computes it: a function of the current gap and relative velocity only.
struct StateForce {
  const CollisionModel& model;
  double h0;
  bool dry;             ///< the law has no force
  bool acts_below_min;  ///< the law acts below h_min too (washino), with h_min for the gap
  bool hertz;

  struct Parts {
    double contact = 0.0;  ///< solid contact force
    double viscous = 0.0;  ///< film force
    bool above_min = false;  ///< h > h_min(v): a law acting below h_min uses h itself there, h_min below
    [[nodiscard]] double total() const noexcept { return contact + viscous; }
  };

  [[nodiscard, gnu::always_inline]] Parts operator()(double h, double v) const noexcept {
    Parts f;
    if (hertz && h < 0.0) f.contact = model.contact_force(-h, v);
    if (dry || h >= h0) return f;
    f.above_min = h > model.criterion_gap(v);  // the DEM refuses [model.effects]: the seed's model
    if (acts_below_min || f.above_min) f.viscous = model.law_force(h, v);
    return f;
  }
};

// flatten: inline the whole force evaluation into the step loop (GCC otherwise stopped doing so
// as this file grew, and the step cost went from 16 to 26 ns)
[[gnu::flatten]] Outcome solve_plain(const Case& c, const CollisionModel& model, Outcome out) {
  const DemSettings& s = c.solver.dem;
  const double m_i = mass(c.striker), m_j = mass(c.target);
  const double kick_i = 0.5 * s.dt / m_i, kick_j = 0.5 * s.dt / m_j;  // half kick per unit force
  const double h0 = c.liquid.film_thickness;
  const double dt = s.dt;
  const double v0 = model.v0();
  const double arrest = std::max(model.arrest_speed(), dem_arrest_fraction * v0);
  const LubricationTraits& law = traits(c.model.lubrication);
  const StateForce force{model, h0, !law.has_force, law.acts_below_min_separation, c.model.contact == ContactLaw::hertz};
  const State y0 = model.initial_state();
  Pair p{y0[0], y0[1], y0[2], y0[3]};
  const double t0 = model.initial_time();
  const double start_gap = model.gap(y0);
  Recorder rec{out, model};

  bool was_viscous = false, in_film = false, touched = false, in_contact = false;
  bool force_seen = false, released = c.model.contact == ContactLaw::instantaneous;
  double peak_recede = 0.0;  // largest separating speed in contact
  unsigned last_flags = 0;   // switch flags of the last step (see below)
  StateForce::Parts parts = force(start_gap + p.xj - p.xi, p.vi - p.vj);
  double f = parts.total();
  const long steps = static_cast<long>(std::ceil((s.t_end - t0) / dt));
  long until_output = s.stride;
  long n = 0;
  while (n < steps) {
    // half kick, drift, force at the half-step velocity, half kick
    p.vi -= kick_i * f;
    p.vj += kick_j * f;
    p.xi += dt * p.vi;
    p.xj += dt * p.vj;
    const double h = start_gap + p.xj - p.xi;
    parts = force(h, p.vi - p.vj);
    f = parts.total();
    p.vi -= kick_i * f;
    p.vj += kick_j * f;
    ++n;
    const bool output = --until_output == 0;
    if (output) until_output = s.stride;
    // Bookkeeping only where something can change: inside the film or with a force acting; the
    // event records only when a switch flag differs from the last step's.
    if (h >= h0 && f == 0.0 && !output && !in_film) continue;
    const unsigned flags = (h < h0 ? 1u : 0u) | (parts.above_min ? 2u : 0u) | (h < 0.0 ? 4u : 0u) |
                           (parts.contact > 0.0 ? 8u : 0u);
    const bool switched = flags != last_flags;
    last_flags = flags;
    double v = p.vi - p.vj;
    if (h < 0.0) out.max_overlap = std::max(out.max_overlap, -h);
    if (!switched && !output && s.readout == DemReadout::paper) continue;
    // the film's switch: the h_min crossing (a law acting below h_min stays on, with h_min)
    const bool viscous_on = parts.above_min;
    const double t = t0 + static_cast<double>(n) * dt;  // computed here, off the hot path
    if (!touched && h < 0.0 && c.model.contact == ContactLaw::instantaneous && v > 0.0) {
      // instantaneous contact: the relative velocity reverses at the end of this step
      const double v_after = kernels::instantaneous_rebound(c.restitution_dry, v);
      const double v_cm = (m_i * p.vi + m_j * p.vj) / (m_i + m_j);
      p.vi = v_cm + v_after * m_j / (m_i + m_j);
      p.vj = v_cm - v_after * m_i / (m_i + m_j);
      rec.event(EventKind::solid_contact, t, p);
      rec.event(EventKind::contact_end, t, p);
      touched = true;
      force_seen = true;  // an impulse, though no force is ever non-zero at a step end
      v = v_after;
    }
    // bookkeeping of events (recorded where the plain scheme sees them: at step ends)
    force_seen = force_seen || f != 0.0;
    if (!in_film && h < h0 && !touched) {
      in_film = true;
      rec.event(EventKind::film_contact, t, p);
      if (!viscous_on) rec.event(EventKind::switch_off, t, p);
      was_viscous = viscous_on;
    }
    if (in_film && was_viscous != viscous_on && h < h0) {
      rec.event(viscous_on ? EventKind::switch_on : EventKind::switch_off, t, p);
    }
    was_viscous = viscous_on;
    const bool contact_now = h < 0.0 && c.model.contact == ContactLaw::hertz &&
                             (c.model.damping == Damping::liggghts || parts.contact > 0.0);
    if (contact_now && !in_contact && !touched) {
      rec.event(EventKind::solid_contact, t, p);
      touched = in_contact = true;
    } else if (in_contact && !contact_now) {
      rec.event(EventKind::contact_end, t, p);
      in_contact = false;
      released = true;
    }

    if (s.readout == DemReadout::film_exit) {
      if (touched && released && h >= h0) {
        rec.event(EventKind::separation, t, p);
        out.stats.steps = n;
        finish(out, model, p, t, true, -v / v0, false);
        return out;
      }
      // a law acting below h_min can overdamp the rebound: in contact the overlap only creeps back
      if (in_contact) peak_recede = std::max(peak_recede, -v);
      const bool stalled_in_contact = in_contact && law.acts_below_min_separation &&
                                      peak_recede > 10.0 * arrest && -v < arrest;
      const bool arrested = stalled_in_contact || (h < h0 && in_film && !in_contact && (!touched || released) &&
                                                   (touched ? -v : v) < arrest);
      if (arrested) {
        rec.event(EventKind::arrest, t, p);
        out.stats.steps = n;
        finish(out, model, p, t, false, 0.0, !touched);
        return out;
      }
    } else if (output && force_seen && f == 0.0 && h >= h0) {
      rec.event(EventKind::separation, t, p);
      out.stats.steps = n;
      finish(out, model, p, t, true, -v / v0, false);
      return out;
    }
  }
  const double t = t0 + static_cast<double>(n) * dt;
  rec.event(EventKind::time_limit, t, p);
  out.stats.steps = n;
  const double e_final = s.readout == DemReadout::paper ? (p.vj - p.vi) / v0 : 0.0;
  finish(out, model, p, t, false, e_final, !touched);
  return out;
}

// ------------------------------------------------------------------ event-aware scheme

/// One velocity-Verlet step of length h in phase `phase` from (y, a), with the closing kick
/// at the new velocity (two fixed-point corrections). Returns the new acceleration.
std::array<double, 2> verlet_step(const CollisionModel& model, Phase phase, State& y,
                                  const std::array<double, 2>& a, double h) {
  State rate{};
  const double vhi = y[state::v_striker] + 0.5 * h * a[0];
  const double vhj = y[state::v_target] + 0.5 * h * a[1];
  y[state::x_striker] += h * vhi;
  y[state::x_target] += h * vhj;
  std::array<double, 2> a_new = a;
  for (int k = 0; k < 3; ++k) {
    y[state::v_striker] = vhi + 0.5 * h * a_new[0];
    y[state::v_target] = vhj + 0.5 * h * a_new[1];
    model.rhs(phase, y, rate);
    a_new = {rate[state::v_striker], rate[state::v_target]};
  }
  y[state::v_striker] = vhi + 0.5 * h * a_new[0];
  y[state::v_target] = vhj + 0.5 * h * a_new[1];
  return a_new;
}

std::array<double, 2> acceleration(const CollisionModel& model, Phase phase, const State& y) {
  State rate{};
  model.rhs(phase, y, rate);
  return {rate[state::v_striker], rate[state::v_target]};
}

/// The state at fraction theta of a step, from the cubic Hermite interpolant of the positions
/// (and its derivative for the velocities).
State interpolate(const State& y0, const State& y1, double h, double theta) {
  const double s = theta, s2 = s * s, s3 = s2 * s;
  const double h00 = 2 * s3 - 3 * s2 + 1, h10 = s3 - 2 * s2 + s, h01 = -2 * s3 + 3 * s2, h11 = s3 - s2;
  const double d00 = (6 * s2 - 6 * s) / h, d10 = 3 * s2 - 4 * s + 1, d01 = (-6 * s2 + 6 * s) / h, d11 = 3 * s2 - 2 * s;
  State y = y0;
  for (int k : {0, 1}) {
    const double x0 = y0[k], x1 = y1[k], v0 = y0[k + 2], v1 = y1[k + 2];
    y[k] = h00 * x0 + h10 * h * v0 + h01 * x1 + h11 * h * v1;
    y[k + 2] = d00 * x0 + d10 * v0 + d01 * x1 + d11 * v1;
  }
  return y;
}

bool crosses(int direction, double g0, double g1) {
  if (direction < 0) return g0 > 0.0 && g1 <= 0.0;
  if (direction > 0) return g0 < 0.0 && g1 >= 0.0;
  return (g0 > 0.0) != (g1 > 0.0);
}

/// Integrates a Hertz contact in the smooth contact coordinates of ContactFrame with fixed
/// Heun (RK2) steps dsigma = dt/T (in the bulk of the contact one step is about dt), until the
/// contact ends; the end is located by bisection on the linear interpolant of the last step.
/// Returns the number of steps; y comes back in time and displacement coordinates, t updated.
enum class ContactExit { ended, arrested, time_up };

ContactExit contact_in_smooth_coordinates(const CollisionModel& model, double dt, double t_end, double arrest, State& y,
                                          double& t, long& steps, Recorder& rec, Outcome& out) {
  const ContactFrame frame = model.contact_frame(t, y);
  model.to_contact_coordinates(frame, t, y);
  const double dsigma = dt / frame.time;
  auto g_end = [&](const State& s) { return model.contact_event_value(frame, EventKind::contact_end, s); };
  State k1{}, k2{}, mid{}, next{};
  steps = 0;
  bool compressing = true;
  // a law acting in contact (washino) can overdamp the rebound
  const bool washino = traits(model.collision_case().model.lubrication).acts_below_min_separation;
  double peak_recede = 0.0;  // largest separating speed so far
  auto pair_of = [&](const State& s) {
    State copy = s;
    const double time = model.from_contact_coordinates(frame, copy);
    return std::pair{Pair{copy[0], copy[1], copy[2], copy[3]}, time};
  };
  for (;;) {
    model.contact_rhs(frame, y, k1);
    for (int i = 0; i < state::size; ++i) mid[i] = y[i] + dsigma * k1[i];
    model.contact_rhs(frame, mid, k2);
    for (int i = 0; i < state::size; ++i) next[i] = y[i] + 0.5 * dsigma * (k1[i] + k2[i]);
    ++steps;
    const double q = next[contact_state::q];
    out.max_overlap = std::max(out.max_overlap, q > 0.0 ? q * q * q * q : 0.0);
    if (compressing && model.approach_speed(next) <= 0.0) {
      compressing = false;
      const auto [p, time] = pair_of(next);
      rec.event(EventKind::max_overlap, time, p);
    }
    for (double value : next) {
      if (!std::isfinite(value)) throw NumericalError("DEM contact: the state became non-finite; reduce --dt");
    }
    const double g0 = g_end(y), g1 = g_end(next);
    if ((g0 > 0.0 || steps == 1) && g1 <= 0.0) {
      double lo = 0.0, hi = 1.0;
      for (int it = 0; it < 60; ++it) {
        const double m = 0.5 * (lo + hi);
        State s{};
        for (int i = 0; i < state::size; ++i) s[i] = y[i] + m * (next[i] - y[i]);
        (g_end(s) > 0.0 ? lo : hi) = m;
      }
      for (int i = 0; i < state::size; ++i) y[i] += hi * (next[i] - y[i]);
      t = model.from_contact_coordinates(frame, y);
      return ContactExit::ended;
    }
    y = next;
    // washino can overdamp the rebound: the overlap only creeps back to zero
    peak_recede = std::max(peak_recede, -model.approach_speed(y));
    // A normal contact takes about 4 T/dt steps. Far more means a washino rebound creeping back
    // (overdamped; the contact clock slows as the overlap vanishes): count it as arrested.
    const bool creeping = washino && !compressing && static_cast<double>(steps) > 100.0 * frame.time / dt + 1000.0;
    const bool stalled = creeping || (washino && peak_recede > 10.0 * arrest && -model.approach_speed(y) < arrest);
    if (!washino && static_cast<double>(steps) > 1000.0 * frame.time / dt + 1e5) {
      throw NumericalError("DEM contact did not end within 1000 Hertz time scales");
    }
    if (stalled || y[contact_state::t] >= t_end) {
      t = model.from_contact_coordinates(frame, y);
      return stalled ? ContactExit::arrested : ContactExit::time_up;
    }
  }
}

bool is_switch(EventKind k) {
  return k != EventKind::max_overlap && k != EventKind::arrest && k != EventKind::time_limit;
}

Outcome solve_event_aware(const Case& c, const CollisionModel& model, Outcome out, const StepObserver& observe) {
  const DemSettings& s = c.solver.dem;
  const double h0 = c.liquid.film_thickness;
  const double v0 = model.v0();
  State y = model.initial_state();
  double t = model.initial_time();
  Phase phase = Phase::free_approach;
  std::array<double, 2> a = acceleration(model, phase, y);
  Recorder rec{out, model};
  auto pair = [](const State& st) { return Pair{st[0], st[1], st[2], st[3]}; };
  bool force_seen = false;
  EventKind last_kind = EventKind::film_contact;
  const double arrest = std::max(model.arrest_speed(), dem_arrest_fraction * v0);
  long n = 0;
  auto finished_by_separation = [&](bool rebound, double e) {
    out.stats.steps = n;
    finish(out, model, pair(y), t, rebound, e, !is_receding(phase) && phase != Phase::finished);
    return out;
  };

  while (t < s.t_end) {
    double remaining = s.dt;
    if (model.uses_contact_coordinates(phase)) {
      // the Hertz force with its delta^{1/4} damping is not smooth in t at either end of
      // contact: fixed steps in t would lose the second order there (observed: 1.25)
      long contact_steps = 0;
      const ContactExit exit = contact_in_smooth_coordinates(model, s.dt, s.t_end, arrest, y, t, contact_steps, rec, out);
      n += contact_steps - 1;
      if (exit != ContactExit::ended) {
        rec.event(exit == ContactExit::arrested ? EventKind::arrest : EventKind::time_limit, t, pair(y));
        out.stats.steps = n;
        const double e_final = s.readout == DemReadout::paper ? -model.approach_speed(y) / v0 : 0.0;
        finish(out, model, pair(y), t, false, e_final, false);
        return out;
      }
      rec.event(EventKind::contact_end, t, pair(y));
      phase = model.next_phase(phase, EventKind::contact_end, y);
      while (auto now = model.immediate(phase, y)) {
        rec.event(now->kind, t, pair(y));
        phase = now->next;
      }
      a = acceleration(model, phase, y);
      remaining = 0.0;
    }
    while (remaining > 0.0) {
      State trial = y;
      const std::array<double, 2> a_trial = verlet_step(model, phase, trial, a, remaining);
      // the earliest force switch inside this (part of a) step
      double theta = 2.0;
      EventKind kind = EventKind::time_limit;
      for (const EventSpec& ev : model.events(phase)) {
        if (!is_switch(ev.kind)) continue;
        const double g0 = model.event_value(phase, ev.kind, t, y);
        const double g1 = model.event_value(phase, ev.kind, t + remaining, trial);
        if (!crosses(ev.direction, g0, g1)) continue;
        double lo = 0.0, hi = 1.0;
        for (int it = 0; it < 60; ++it) {
          const double mid = 0.5 * (lo + hi);
          const State ym = interpolate(y, trial, remaining, mid);
          if (crosses(ev.direction, g0, model.event_value(phase, ev.kind, t + mid * remaining, ym))) hi = mid;
          else lo = mid;
        }
        if (hi < theta) {
          theta = hi;
          kind = ev.kind;
        }
      }
      if (phase == Phase::contact) out.max_overlap = std::max(out.max_overlap, -model.gap(trial));
      if (theta > 1.0) {
        y = trial;
        a = a_trial;
        t += remaining;
        remaining = 0.0;
        break;
      }
      // land on the switch with a shortened step of the old phase, then change phase
      const double part = theta * remaining;
      a = verlet_step(model, phase, y, a, part);
      t += part;
      remaining -= part;
      rec.event(kind, t, pair(y));
      last_kind = kind;
      phase = model.next_phase(phase, kind, y);
      if (kind == EventKind::solid_contact && c.model.contact == ContactLaw::instantaneous) {
        rec.event(EventKind::contact_end, t, pair(y));
        force_seen = true;  // an impulse, though no force is ever non-zero at a step end
      }
      while (auto now = model.immediate(phase, y)) {
        rec.event(now->kind, t, pair(y));
        last_kind = now->kind;
        phase = now->next;
      }
      a = acceleration(model, phase, y);
      if (model.uses_contact_coordinates(phase)) break;  // the contact runs in its own coordinates
      if (phase == Phase::finished && (s.readout == DemReadout::film_exit || last_kind != EventKind::separation)) {
        const bool rebound = last_kind == EventKind::separation;
        return finished_by_separation(rebound, rebound ? -model.approach_speed(y) / v0 : 0.0);
      }
    }
    ++n;
    if (observe) observe(t, y);
    const double v = model.approach_speed(y);
    const double f = -a[0] * mass(c.striker);
    force_seen = force_seen || f != 0.0;
    if (s.readout == DemReadout::film_exit) {
      const bool in_film = phase == Phase::film_approach || phase == Phase::film_recede ||
                           (traits(c.model.lubrication).acts_below_min_separation && phase != Phase::free_approach);
      if (in_film && (is_receding(phase) ? -v : v) < arrest) {
        rec.event(EventKind::arrest, t, pair(y));
        return finished_by_separation(false, 0.0);
      }
    } else if (n % s.stride == 0 && force_seen && f == 0.0 && model.gap(y) >= h0) {
      return finished_by_separation(true, -v / v0);  // its separation event is already recorded
    }
  }
  rec.event(EventKind::time_limit, t, pair(y));
  out.stats.steps = n;
  const double e_final = s.readout == DemReadout::paper ? -model.approach_speed(y) / v0 : 0.0;
  finish(out, model, pair(y), t, false, e_final, !is_receding(phase) && phase != Phase::finished);
  return out;
}

}  // namespace

double dem_start_gap(const Case& c, double v0) {
  return c.liquid.film_thickness + (dem_free_steps + 0.5) * v0 * c.solver.dem.dt;
}

namespace {

/// The checks and the empty outcome every DEM run starts from.
Outcome start_outcome(const Case& c, double v0) {
  const DemSettings& s = c.solver.dem;
  if (s.t_end / s.dt > 4e10) {
    throw InputError(fmt::format("--dt = {} with a run of {} s (model.time_limit, default 0.2 s) is {:.3g} steps; "
                                 "allowed: at most 4e10", s.dt, s.t_end, s.t_end / s.dt));
  }
  Outcome out;
  out.v0 = v0;
  out.St = stokes_number(c, v0);
  out.Ca = capillary_number(c, v0);
  out.rtol = nan;
  out.closest_gap = nan;
  return out;
}

}  // namespace

Outcome solve_dem(const Case& c, double v0) {
  require_supported(c, SolverKind::dem);
  Outcome out = start_outcome(c, v0);
  const CollisionModel model(c, v0, dem_start_gap(c, v0));
  if (c.solver.dem.scheme == DemScheme::plain) return solve_plain(c, model, out);
  return solve_event_aware(c, model, out, {});
}

Outcome solve_dem_observed(const Case& c, double v0, const StepObserver& observe) {
  require_supported(c, SolverKind::dem);
  Outcome out = start_outcome(c, v0);
  const CollisionModel model(c, v0, dem_start_gap(c, v0));
  observe(model.initial_time(), model.initial_state());
  return solve_event_aware(c, model, out, observe);
}

}  // namespace pendular
