#include "dem/dem.hpp"

#include <cmath>
#include <limits>
#include <optional>
#include <utility>

#include "src/capabilities.hpp"
#include "src/collision_model.hpp"
#include "pendular/errors.hpp"
#include "src/outcome_builder.hpp"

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

State as_state(const Pair& p) { return {p.xi, p.xj, p.vi, p.vj, 0.0, 0.0}; }

/// The DEM's read-out rules (see OutcomeRules): it keeps no work integrals and no tolerance,
/// reads the signed outcome against h0, and without a switch-off takes the final gap as the
/// closest gap whatever the direction the collision ended in.
OutcomeRules dem_rules(const Case& c) {
  return {OutcomeRules::ClosestGapFallback::final_gap, c.liquid.film_thickness, nan};
}

/// Records event k at time t for the pair: its gap and approach speed v_i - v_j.
void record(OutcomeBuilder& out, const CollisionModel& model, EventKind k, double t, const Pair& p) {
  out.event(k, t, model.gap(std::array{p.xi, p.xj, p.vi, p.vj, 0.0, 0.0}), p.vi - p.vj);
}

/// The outcome of a DEM run that ended at time t with the pair p after `steps` steps; e as
/// the read-out gives it. The DEM keeps no work integrals: their energy terms are NaN.
Outcome finish(OutcomeBuilder& out, const CollisionModel& model, const Pair& p, double t, long steps, bool rebound,
               double e, bool approaching) {
  SolverStats stats;
  stats.steps = steps;
  return out.finish({rebound, e, approaching, t, model.gap(as_state(p)), p.vi, p.vj, nan, nan}, stats);
}

/// The force as LIGGGHTS computes it: a function of the current gap and relative velocity only.
struct StateForce {
  const CollisionModel& model;
  double h0;
  bool dry;             ///< the law has no force
  bool acts_below_min;  ///< the law acts below h_min too (washino), with h_min for the gap
  bool hertz;

  struct Parts {
    double contact = 0.0;    ///< solid contact force
    double viscous = 0.0;    ///< film force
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

// ------------------------------------------------------------------ plain scheme

/// What the plain scheme keeps fixed through a run.
struct PlainSetup {
  const Case& c;
  const DemSettings& s;
  double m_i, m_j;
  double kick_i, kick_j;  ///< half kick per unit force: dt / (2 m) [s/kg]
  double h0, dt, v0;
  double arrest;  ///< arrest speed [m/s]
  const LubricationTraits& law;
  StateForce force;
  double t0;         ///< time of the initial state [s]
  double start_gap;  ///< gap at zero displacements [m]
  long steps;        ///< steps to t_end
};

PlainSetup plain_setup(const Case& c, const CollisionModel& model) {
  const DemSettings& s = c.solver.dem;
  const double m_i = mass(c.striker), m_j = mass(c.target);
  const double h0 = c.liquid.film_thickness;
  const double v0 = model.v0();
  const LubricationTraits& law = traits(c.model.lubrication);
  const double t0 = model.initial_time();
  return {
      c,
      s,
      m_i,
      m_j,
      0.5 * s.dt / m_i,
      0.5 * s.dt / m_j,
      h0,
      s.dt,
      v0,
      std::max(model.arrest_speed(), dem_arrest_fraction * v0),
      law,
      StateForce{model, h0, !law.has_force, law.acts_below_min_separation, traits(c.model.contact).has_contact_phase},
      t0,
      model.gap(model.initial_state()),
      static_cast<long>(std::ceil((s.t_end - t0) / s.dt))};
}

/// One step from the pair p under force f (on j; on i: -f) [N]: v += dt/2 a; x += dt v;
/// a = F(x, v_half)/m; v += dt/2 a. The closing kick's force is the next step's opening kick's.
/// Returns the new gap; parts and f become the force at the new state.
[[gnu::always_inline]] inline double plain_step(const PlainSetup& k, Pair& p, StateForce::Parts& parts, double& f) {
  p.vi -= k.kick_i * f;
  p.vj += k.kick_j * f;
  p.xi += k.dt * p.vi;
  p.xj += k.dt * p.vj;
  const double h = k.start_gap + p.xj - p.xi;
  parts = k.force(h, p.vi - p.vj);
  f = parts.total();
  p.vi -= k.kick_i * f;
  p.vj += k.kick_j * f;
  return h;
}

/// Where the plain scheme stands in the collision, as seen at step ends.
struct PlainEvents {
  bool was_viscous = false, in_film = false, touched = false, in_contact = false;
  bool force_seen = false;
  bool released = false;     ///< contact has ended (always, for an instantaneous contact)
  double peak_recede = 0.0;  ///< largest separating speed in contact
  unsigned last_flags = 0;   ///< switch flags of the last step (see plain_flags)
};

/// The switches a step end is on: in the film, above h_min, overlapping, contact force on.
/// The event bookkeeping runs only where they differ from the last step's (or at output).
[[gnu::always_inline]] inline unsigned plain_flags(double h, double h0, const StateForce::Parts& parts) {
  return (h < h0 ? 1u : 0u) | (parts.above_min ? 2u : 0u) | (h < 0.0 ? 4u : 0u) | (parts.contact > 0.0 ? 8u : 0u);
}

/// Instantaneous contact: the relative velocity reverses (times e_dry) at the end of the step
/// that overlaps, momentum conserved. Returns the new approach speed.
[[gnu::always_inline]] inline double plain_instantaneous_contact(const PlainSetup& k, const CollisionModel& model,
                                                                 Pair& p, PlainEvents& ev, OutcomeBuilder& out,
                                                                 double t, double v) {
  const double v_after = kernels::instantaneous_rebound(k.c.restitution_dry, v);
  const double v_cm = (k.m_i * p.vi + k.m_j * p.vj) / (k.m_i + k.m_j);
  p.vi = v_cm + v_after * k.m_j / (k.m_i + k.m_j);
  p.vj = v_cm - v_after * k.m_i / (k.m_i + k.m_j);
  record(out, model, EventKind::solid_contact, t, p);
  record(out, model, EventKind::contact_end, t, p);
  ev.touched = true;
  ev.force_seen = true;  // an impulse, though no force is ever non-zero at a step end
  return v_after;
}

/// The events at a step end (recorded where the plain scheme sees them): film entry, the
/// film's h_min switch (a law acting below h_min stays on, with h_min), contact start and end.
[[gnu::always_inline]] inline void plain_book_events(const PlainSetup& k, const CollisionModel& model, const Pair& p,
                                                     const StateForce::Parts& parts, double f, PlainEvents& ev,
                                                     OutcomeBuilder& out, double t, double h) {
  const Case& c = k.c;
  const bool viscous_on = parts.above_min;
  ev.force_seen = ev.force_seen || f != 0.0;
  if (!ev.in_film && h < k.h0 && !ev.touched) {
    ev.in_film = true;
    record(out, model, EventKind::film_contact, t, p);
    if (!viscous_on) record(out, model, EventKind::switch_off, t, p);
    ev.was_viscous = viscous_on;
  }
  if (ev.in_film && ev.was_viscous != viscous_on && h < k.h0) {
    record(out, model, viscous_on ? EventKind::switch_on : EventKind::switch_off, t, p);
  }
  ev.was_viscous = viscous_on;
  const bool contact_now = h < 0.0 && traits(c.model.contact).has_contact_phase &&
                           (c.model.damping == Damping::liggghts || parts.contact > 0.0);
  if (contact_now && !ev.in_contact && !ev.touched) {
    record(out, model, EventKind::solid_contact, t, p);
    ev.touched = ev.in_contact = true;
  } else if (ev.in_contact && !contact_now) {
    record(out, model, EventKind::contact_end, t, p);
    ev.in_contact = false;
    ev.released = true;
  }
}

/// How a plain run ends at a step end, if it does.
struct PlainEnd {
  bool done = false;
  EventKind kind = EventKind::separation;
  bool rebound = false;
  double e = 0.0;
  bool approaching = false;
};

/// The read-out checks at a step end. film-exit: separation where the gap is back at h0 after
/// contact; arrest in the film, or stalled in contact for a law acting below h_min. paper: the
/// first output instant with the force zero and the gap at h0 or more after a force acted.
[[gnu::always_inline]] inline PlainEnd plain_read_out(const PlainSetup& k, PlainEvents& ev, double h, double v,
                                                      double f, bool output) {
  if (k.s.readout == DemReadout::film_exit) {
    if (ev.touched && ev.released && h >= k.h0) return {true, EventKind::separation, true, -v / k.v0, false};
    // a law acting below h_min can overdamp the rebound: in contact the overlap only creeps back
    if (ev.in_contact) ev.peak_recede = std::max(ev.peak_recede, -v);
    const bool stalled_in_contact =
        ev.in_contact && k.law.acts_below_min_separation && ev.peak_recede > 10.0 * k.arrest && -v < k.arrest;
    const bool arrested = stalled_in_contact || (h < k.h0 && ev.in_film && !ev.in_contact &&
                                                 (!ev.touched || ev.released) && (ev.touched ? -v : v) < k.arrest);
    if (arrested) return {true, EventKind::arrest, false, 0.0, !ev.touched};
  } else if (output && ev.force_seen && f == 0.0 && h >= k.h0) {
    return {true, EventKind::separation, true, -v / k.v0, false};
  }
  return {};
}

// flatten: inline the whole force evaluation into the step loop (GCC otherwise stopped doing so
// as this file grew, and the step cost went from 16 to 26 ns); the helpers above are
// always_inline for the same reason
[[gnu::flatten]] Outcome solve_plain(const Case& c, const CollisionModel& model) {
  const PlainSetup k = plain_setup(c, model);
  const DemSettings& s = k.s;
  OutcomeBuilder out(model, dem_rules(c));
  const State y0 = model.initial_state();
  Pair p{y0[0], y0[1], y0[2], y0[3]};
  StateForce::Parts parts = k.force(k.start_gap + p.xj - p.xi, p.vi - p.vj);
  double f = parts.total();
  PlainEvents ev;
  ev.released = c.model.contact == ContactLaw::instantaneous;
  long until_output = s.stride;
  long n = 0;
  while (n < k.steps) {
    const double h = plain_step(k, p, parts, f);
    ++n;
    const bool output = --until_output == 0;
    if (output) until_output = s.stride;
    // Bookkeeping only where something can change: inside the film or with a force acting; the
    // event records only when a switch flag differs from the last step's.
    if (h >= k.h0 && f == 0.0 && !output && !ev.in_film) continue;
    const unsigned flags = plain_flags(h, k.h0, parts);
    const bool switched = flags != ev.last_flags;
    ev.last_flags = flags;
    double v = p.vi - p.vj;
    if (h < 0.0) out.note_overlap(-h);
    if (!switched && !output && s.readout == DemReadout::paper) continue;
    const double t = k.t0 + static_cast<double>(n) * k.dt;  // computed here, off the hot path
    if (!ev.touched && h < 0.0 && c.model.contact == ContactLaw::instantaneous && v > 0.0) {
      v = plain_instantaneous_contact(k, model, p, ev, out, t, v);
    }
    plain_book_events(k, model, p, parts, f, ev, out, t, h);
    const PlainEnd end = plain_read_out(k, ev, h, v, f, output);
    if (end.done) {
      record(out, model, end.kind, t, p);
      return finish(out, model, p, t, n, end.rebound, end.e, end.approaching);
    }
  }
  const double t = k.t0 + static_cast<double>(n) * k.dt;
  record(out, model, EventKind::time_limit, t, p);
  const double e_final = s.readout == DemReadout::paper ? (p.vj - p.vi) / k.v0 : 0.0;
  return finish(out, model, p, t, n, false, e_final, !ev.touched);
}

// ------------------------------------------------------------------ event-aware scheme

/// One velocity-Verlet step of length h in phase `phase` from (y, a), with the closing kick
/// at the new velocity (two fixed-point corrections). Returns the new acceleration.
std::array<double, 2> verlet_step(const CollisionModel& model, Phase phase, State& y, const std::array<double, 2>& a,
                                  double h) {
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

/// One Heun (RK2) step of the contact coordinates: next = y + dsigma/2 (k1 + k2), with
/// k1 = f(y), k2 = f(y + dsigma k1).
void heun_step(const CollisionModel& model, const ContactFrame& frame, double dsigma, const State& y, State& next) {
  State k1{}, k2{}, mid{};
  model.contact_rhs(frame, y, k1);
  for (int i = 0; i < state::size; ++i) mid[i] = y[i] + dsigma * k1[i];
  model.contact_rhs(frame, mid, k2);
  for (int i = 0; i < state::size; ++i) next[i] = y[i] + 0.5 * dsigma * (k1[i] + k2[i]);
}

/// Moves y to where the contact_end function crosses zero on the linear interpolant from y to
/// next (bisection, 60 halvings: to the rounding of the step fraction).
void land_on_contact_end(const CollisionModel& model, const ContactFrame& frame, State& y, const State& next) {
  double lo = 0.0, hi = 1.0;
  for (int it = 0; it < 60; ++it) {
    const double m = 0.5 * (lo + hi);
    State s{};
    for (int i = 0; i < state::size; ++i) s[i] = y[i] + m * (next[i] - y[i]);
    (model.contact_event_value(frame, EventKind::contact_end, s) > 0.0 ? lo : hi) = m;
  }
  for (int i = 0; i < state::size; ++i) y[i] += hi * (next[i] - y[i]);
}

/// How a contact in smooth coordinates ended.
enum class ContactExit { ended, arrested, time_up };

/// Integrates a Hertz contact in the smooth contact coordinates of ContactFrame with fixed
/// Heun (RK2) steps dsigma = dt/T (in the bulk of the contact one step is about dt), until the
/// contact ends; the end is located by bisection on the linear interpolant of the last step.
/// Sets `steps` to the number of steps; y comes back in time and displacement coordinates, t updated.
ContactExit contact_in_smooth_coordinates(const CollisionModel& model, double dt, double t_end, double arrest, State& y,
                                          double& t, long& steps, OutcomeBuilder& out) {
  const ContactFrame frame = model.contact_frame(t, y);
  model.to_contact_coordinates(frame, t, y);
  const double dsigma = dt / frame.time;
  State next{};
  steps = 0;
  bool compressing = true;
  // a law acting in contact (washino) can overdamp the rebound
  const bool washino = traits(model.collision_case().model.lubrication).acts_below_min_separation;
  double peak_recede = 0.0;  // largest separating speed so far
  for (;;) {
    heun_step(model, frame, dsigma, y, next);
    ++steps;
    const double q = next[contact_state::q];
    out.note_overlap(q > 0.0 ? q * q * q * q : 0.0);
    if (compressing && model.approach_speed(next) <= 0.0) {
      compressing = false;
      State copy = next;
      const double time = model.from_contact_coordinates(frame, copy);
      record(out, model, EventKind::max_overlap, time, Pair{copy[0], copy[1], copy[2], copy[3]});
    }
    for (double value : next) {
      if (!std::isfinite(value)) throw NumericalError("DEM contact: the state became non-finite; reduce --dt");
    }
    const double g0 = model.contact_event_value(frame, EventKind::contact_end, y);
    const double g1 = model.contact_event_value(frame, EventKind::contact_end, next);
    if ((g0 > 0.0 || steps == 1) && g1 <= 0.0) {
      land_on_contact_end(model, frame, y, next);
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

Pair pair_of(const State& st) { return Pair{st[0], st[1], st[2], st[3]}; }

/// The earliest force switch inside a step of length h from (t, y) to trial: its fraction
/// theta of the step (bisection on the step's cubic Hermite interpolant), 2 if none.
struct Switch {
  double theta = 2.0;
  EventKind kind = EventKind::time_limit;
};

Switch earliest_switch(const CollisionModel& model, Phase phase, double t, const State& y, const State& trial,
                       double h) {
  Switch first;
  for (const EventSpec& ev : model.events(phase)) {
    if (!is_switch(ev.kind)) continue;
    const double g0 = model.event_value(phase, ev.kind, t, y);
    const double g1 = model.event_value(phase, ev.kind, t + h, trial);
    if (!crosses(ev.direction, g0, g1)) continue;
    double lo = 0.0, hi = 1.0;
    for (int it = 0; it < 60; ++it) {
      const double mid = 0.5 * (lo + hi);
      const State ym = interpolate(y, trial, h, mid);
      if (crosses(ev.direction, g0, model.event_value(phase, ev.kind, t + mid * h, ym)))
        hi = mid;
      else
        lo = mid;
    }
    if (hi < first.theta) first = {hi, ev.kind};
  }
  return first;
}

/// The event-aware scheme: whole steps of dt, each split at the force switches inside it, a
/// Hertz contact in its own coordinates, and the read-out checked after every whole step.
class EventAwareRun {
 public:
  EventAwareRun(const Case& c, const CollisionModel& model, const StepObserver& observe)
      : c_(c),
        s_(c.solver.dem),
        model_(model),
        observe_(observe),
        out_(model, dem_rules(c)),
        y_(model.initial_state()),
        t_(model.initial_time()),
        a_(acceleration(model, phase_, y_)),
        arrest_(std::max(model.arrest_speed(), dem_arrest_fraction * model.v0())) {}

  Outcome run() {
    while (t_ < s_.t_end) {
      double remaining = s_.dt;
      if (model_.uses_contact_coordinates(phase_)) {
        if (!hertz_contact()) return finish(false, paper_e(), false);
        remaining = 0.0;
      }
      while (remaining > 0.0) {
        if (sub_step(remaining)) return finish_by_separation(last_kind_ == EventKind::separation);
      }
      ++n_;
      if (observe_) observe_(t_, y_);
      if (read_out()) return std::move(*ending_);
    }
    record(out_, model_, EventKind::time_limit, t_, pair_of(y_));
    return finish(false, paper_e(), approaching());
  }

 private:
  /// Runs a Hertz contact in smooth coordinates (the Hertz force with its delta^{1/4} damping
  /// is not smooth in t at either end of contact: fixed steps in t would lose the second order
  /// there, observed 1.25). Returns false if the run ended in it (arrest or t_end).
  bool hertz_contact() {
    long contact_steps = 0;
    const ContactExit exit =
        contact_in_smooth_coordinates(model_, s_.dt, s_.t_end, arrest_, y_, t_, contact_steps, out_);
    n_ += contact_steps - 1;
    if (exit != ContactExit::ended) {
      record(out_, model_, exit == ContactExit::arrested ? EventKind::arrest : EventKind::time_limit, t_, pair_of(y_));
      return false;
    }
    record(out_, model_, EventKind::contact_end, t_, pair_of(y_));
    phase_ = model_.next_phase(phase_, EventKind::contact_end, y_);
    while (auto now = model_.immediate(phase_, y_)) {
      record(out_, model_, now->kind, t_, pair_of(y_));
      phase_ = now->next;
    }
    a_ = acceleration(model_, phase_, y_);
    return true;
  }

  /// One velocity-Verlet step over what remains of the step, or up to the earliest force
  /// switch inside it, which then changes the phase. Returns true if that ended the run
  /// (the collision finished, read at film exit, or finished by an arrest).
  bool sub_step(double& remaining) {
    State trial = y_;
    const std::array<double, 2> a_trial = verlet_step(model_, phase_, trial, a_, remaining);
    const Switch sw = earliest_switch(model_, phase_, t_, y_, trial, remaining);
    if (phase_ == Phase::contact) out_.note_overlap(-model_.gap(trial));
    if (sw.theta > 1.0) {
      y_ = trial;
      a_ = a_trial;
      t_ += remaining;
      remaining = 0.0;
      return false;
    }
    // land on the switch with a shortened step of the old phase, then change phase
    const double part = sw.theta * remaining;
    a_ = verlet_step(model_, phase_, y_, a_, part);
    t_ += part;
    remaining -= part;
    change_phase(sw.kind);
    if (model_.uses_contact_coordinates(phase_)) {
      remaining = 0.0;  // the contact runs in its own coordinates
      return false;
    }
    return phase_ == Phase::finished && (s_.readout == DemReadout::film_exit || last_kind_ != EventKind::separation);
  }

  /// Records switch `kind` at the current state and follows the phase logic: the next phase,
  /// an instantaneous contact's end, the zero-length phases, the new acceleration.
  void change_phase(EventKind kind) {
    record(out_, model_, kind, t_, pair_of(y_));
    last_kind_ = kind;
    phase_ = model_.next_phase(phase_, kind, y_);
    if (kind == EventKind::solid_contact && c_.model.contact == ContactLaw::instantaneous) {
      record(out_, model_, EventKind::contact_end, t_, pair_of(y_));
      force_seen_ = true;  // an impulse, though no force is ever non-zero at a step end
    }
    while (auto now = model_.immediate(phase_, y_)) {
      record(out_, model_, now->kind, t_, pair_of(y_));
      last_kind_ = now->kind;
      phase_ = now->next;
    }
    a_ = acceleration(model_, phase_, y_);
  }

  /// The read-out after a whole step. film-exit: arrest in the film. paper: at output
  /// instants, separated once the force is zero with the gap at h0 or more after a force acted
  /// (its separation event is already recorded). Sets ending_ and returns true if it ended.
  bool read_out() {
    const double v = model_.approach_speed(y_);
    const double f = -a_[0] * mass(c_.striker);
    force_seen_ = force_seen_ || f != 0.0;
    if (s_.readout == DemReadout::film_exit) {
      const bool in_film = phase_ == Phase::film_approach || phase_ == Phase::film_recede ||
                           (traits(c_.model.lubrication).acts_below_min_separation && phase_ != Phase::free_approach);
      if (in_film && (is_receding(phase_) ? -v : v) < arrest_) {
        record(out_, model_, EventKind::arrest, t_, pair_of(y_));
        ending_ = finish(false, 0.0, approaching());
        return true;
      }
    } else if (n_ % s_.stride == 0 && force_seen_ && f == 0.0 && model_.gap(y_) >= c_.liquid.film_thickness) {
      ending_ = finish(true, -v / model_.v0(), approaching());
      return true;
    }
    return false;
  }

  /// A collision that finished in the phase logic: e from the speed there if it rebounded.
  Outcome finish_by_separation(bool rebound) {
    return finish(rebound, rebound ? -model_.approach_speed(y_) / model_.v0() : 0.0, approaching());
  }
  /// The paper read-out's e of a run that never separated: from the final velocities; 0 at film exit.
  [[nodiscard]] double paper_e() const {
    return s_.readout == DemReadout::paper ? -model_.approach_speed(y_) / model_.v0() : 0.0;
  }
  [[nodiscard]] bool approaching() const { return !is_receding(phase_) && phase_ != Phase::finished; }
  Outcome finish(bool rebound, double e, bool approaching) {
    return pendular::finish(out_, model_, pair_of(y_), t_, n_, rebound, e, approaching);
  }

  const Case& c_;
  const DemSettings& s_;
  const CollisionModel& model_;
  const StepObserver& observe_;
  OutcomeBuilder out_;
  State y_;
  double t_;
  Phase phase_ = Phase::free_approach;
  std::array<double, 2> a_;
  bool force_seen_ = false;
  EventKind last_kind_ = EventKind::film_contact;
  double arrest_;
  long n_ = 0;
  std::optional<Outcome> ending_;
};

Outcome solve_event_aware(const Case& c, const CollisionModel& model, const StepObserver& observe) {
  return EventAwareRun(c, model, observe).run();
}

}  // namespace

double dem_start_gap(const Case& c, double v0) {
  return c.liquid.film_thickness + (dem_free_steps + 0.5) * v0 * c.solver.dem.dt;
}

namespace {

/// The step budget every DEM run is checked against: at most 4e10 steps.
void check_step_count(const Case& c) {
  const DemSettings& s = c.solver.dem;
  if (s.t_end / s.dt > 4e10) {
    throw InputError(
        fmt::format("--dt = {} with a run of {} s (model.time_limit, default 0.2 s) is {:.3g} steps; "
                    "allowed: at most 4e10",
                    s.dt, s.t_end, s.t_end / s.dt));
  }
}

}  // namespace

Outcome solve_dem(const Case& c, double v0) {
  require_supported(c, SolverKind::dem);
  check_step_count(c);
  const CollisionModel model(c, v0, dem_start_gap(c, v0));
  if (c.solver.dem.scheme == DemScheme::plain) return solve_plain(c, model);
  return solve_event_aware(c, model, {});
}

Outcome solve_dem_observed(const Case& c, double v0, const StepObserver& observe) {
  require_supported(c, SolverKind::dem);
  check_step_count(c);
  const CollisionModel model(c, v0, dem_start_gap(c, v0));
  observe(model.initial_time(), model.initial_state());
  return solve_event_aware(c, model, observe);
}

}  // namespace pendular
