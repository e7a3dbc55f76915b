#include "reference/reference_solver.hpp"

#include <cmath>
#include <exception>
#include <limits>
#include <vector>

#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include "reference/sundials_raii.hpp"

namespace pendular {
namespace {

/// Sundman time after which a washino contact counts as creeping (see enter()).
constexpr double contact_sigma_limit = 1e4;

/// Everything the CVODE callbacks need; exceptions never cross CVODE's C frames.
/// The independent variable is t, except in Hertz contact, where it is the Sundman time sigma
/// of ContactFrame and the state is in contact coordinates.
struct Integration {
  const CollisionModel* model;
  Phase phase;
  bool contact_coordinates = false;
  ContactFrame frame{};
  std::vector<EventSpec> active;
  std::string last_error;
};

int rhs_callback(realtype /*t*/, N_Vector y, N_Vector ydot, void* user_data) {
  auto* in = static_cast<Integration*>(user_data);
  const std::span<const double> state_view{N_VGetArrayPointer(y), state::size};
  const std::span<double> rate{N_VGetArrayPointer(ydot), state::size};
  if (in->contact_coordinates) in->model->contact_rhs(in->frame, state_view, rate);
  else in->model->rhs(in->phase, state_view, rate);
  return 0;
}

int root_callback(realtype t, N_Vector y, realtype* g, void* user_data) {
  auto* in = static_cast<Integration*>(user_data);
  const std::span<const double> state_view{N_VGetArrayPointer(y), state::size};
  for (std::size_t i = 0; i < in->active.size(); ++i) {
    g[i] = in->contact_coordinates ? in->model->contact_event_value(in->frame, in->active[i].kind, state_view)
                                   : in->model->event_value(in->phase, in->active[i].kind, t, state_view);
  }
  return 0;
}

void error_callback(int /*code*/, const char* module, const char* function, char* msg,
                    void* user_data) {
  auto* in = static_cast<Integration*>(user_data);
  try {
    in->last_error = std::string(module) + "::" + function + ": " + msg;
  } catch (...) {  // never throw through CVODE
  }
}

/// Absolute tolerances per state component, scaled from rtol by the problem's own sizes: the
/// smallest gap that matters (or, in contact coordinates, the Hertz scales), v0, and the
/// initial kinetic energy.
void set_absolute_tolerances(const CollisionModel& model, double rtol, const ContactFrame* frame,
                             N_Vector atol) {
  const double h0 = model.film_thickness();
  const double h_min0 = model.min_separation(model.v0());
  const double length = 1e-3 * std::min(h0, h_min0 > 0.0 ? h_min0 : h0);
  double* a = N_VGetArrayPointer(atol);
  if (frame) {
    a[contact_state::q] = 1e-3 * rtol * std::pow(frame->length, 0.25);
    a[contact_state::t] = 1e-3 * rtol * frame->time;
  } else {
    a[state::x_striker] = a[state::x_target] = rtol * length;
  }
  a[state::v_striker] = a[state::v_target] = 1e-3 * rtol * model.v0();
  a[state::viscous_work] = a[state::contact_work] = 1e-3 * rtol * model.initial_kinetic_energy();
}

void accumulate(void* mem, SolverStats& s) {
  long n = 0;
  CVodeGetNumSteps(mem, &n); s.steps += n;
  CVodeGetNumRhsEvals(mem, &n); s.rhs_evals += n;
  CVodeGetNumGEvals(mem, &n); s.root_evals += n;
  CVodeGetNumErrTestFails(mem, &n); s.error_test_failures += n;
  CVodeGetNumNonlinSolvIters(mem, &n); s.nonlinear_iterations += n;
  CVodeGetNumNonlinSolvConvFails(mem, &n); s.nonlinear_convergence_failures += n;
}

}  // namespace

Outcome solve_reference(const Case& c, double v0) {
  const CollisionModel model(c, v0);
  const double rtol = c.solver.rtol;

  Integration in{&model, Phase::free_approach, false, {}, {}, {}};
  sundials::Context ctx;
  sundials::NVectorPtr y(sundials::check_ptr(N_VNew_Serial(state::size, ctx), "N_VNew_Serial"));
  sundials::NVectorPtr atol(sundials::check_ptr(N_VNew_Serial(state::size, ctx), "N_VNew_Serial"));
  sundials::NonlinearSolverPtr nls(
      sundials::check_ptr(SUNNonlinSol_FixedPoint(y.get(), 0, ctx), "SUNNonlinSol_FixedPoint"));
  sundials::CvodeMem mem(sundials::check_ptr(CVodeCreate(CV_ADAMS, ctx), "CVodeCreate"));

  const State y0 = model.initial_state();
  std::copy(y0.begin(), y0.end(), N_VGetArrayPointer(y.get()));
  double t = model.initial_time();
  set_absolute_tolerances(model, rtol, nullptr, atol.get());

  sundials::check(CVodeSetErrHandlerFn(mem.get(), error_callback, &in), "CVodeSetErrHandlerFn");
  sundials::check(CVodeInit(mem.get(), rhs_callback, t, y.get()), "CVodeInit");
  sundials::check(CVodeSetUserData(mem.get(), &in), "CVodeSetUserData");
  sundials::check(CVodeSVtolerances(mem.get(), rtol, atol.get()), "CVodeSVtolerances");
  sundials::check(CVodeSetNonlinearSolver(mem.get(), nls.get()), "CVodeSetNonlinearSolver");
  sundials::check(CVodeSetMaxNumSteps(mem.get(), c.solver.max_steps), "CVodeSetMaxNumSteps");

  Outcome out;
  out.v0 = v0;
  out.St = stokes_number(c, v0);
  out.Ca = capillary_number(c, v0);
  out.rtol = rtol;
  out.closest_gap = std::numeric_limits<double>::quiet_NaN();
  double* yv = N_VGetArrayPointer(y.get());
  const std::span<double> state_view{yv, state::size};
  // t is physical time throughout; CVODE's own variable is sigma in contact coordinates.
  double cvode_t = t;
  auto record = [&](EventKind kind) {
    if (in.contact_coordinates) {
      const double q = yv[contact_state::q];
      out.events.push_back({kind, yv[contact_state::t], -q * q * q * q, model.approach_speed(state_view)});
    } else {
      out.events.push_back({kind, t, model.gap(state_view), model.approach_speed(state_view)});
    }
  };

  // Hands the active events to CVODE's root finding.
  auto watch_events = [&] {
    std::vector<int> directions;
    for (const EventSpec& e : in.active) directions.push_back(e.direction);
    sundials::check(CVodeRootInit(mem.get(), static_cast<int>(in.active.size()), root_callback),
                    "CVodeRootInit");
    sundials::check(CVodeSetRootDirection(mem.get(), directions.data()), "CVodeSetRootDirection");
  };

  // Enters a phase: applies zero-length phases, then (re)starts CVODE with its events.
  auto enter = [&](Phase p) {
    while (auto now = model.immediate(p, state_view)) {
      record(now->kind);
      p = now->next;
    }
    if (p != Phase::finished && !model.uses_contact_coordinates(p) && c.model.time_limit &&
        t >= *c.model.time_limit) {
      record(EventKind::time_limit);  // the limit fell inside a contact, which was completed
      p = Phase::finished;
    }
    in.phase = p;
    if (p == Phase::finished) return;
    in.contact_coordinates = model.uses_contact_coordinates(p);
    if (in.contact_coordinates) {
      in.frame = model.contact_frame(t, state_view);
      model.to_contact_coordinates(in.frame, t, state_view);
      cvode_t = 0.0;
    } else {
      cvode_t = t;
    }
    const auto events = model.events(p);
    in.active.assign(events.begin(), events.end());
    sundials::check(CVodeReInit(mem.get(), cvode_t, y.get()), "CVodeReInit");
    set_absolute_tolerances(model, rtol, in.contact_coordinates ? &in.frame : nullptr, atol.get());
    sundials::check(CVodeSVtolerances(mem.get(), rtol, atol.get()), "CVodeSVtolerances");
    // In contact the clock is sigma; a normal contact lasts about 10 units of it. A washino
    // rebound that its c v / h_min overdamps creeps back (d(delta)/dt ~ -delta^{3/2}, q ~
    // sigma^{-1/5}) and never ends: past contact_sigma_limit it counts as arrested in contact.
    double stop_at = 1e300;
    if (in.contact_coordinates && traits(c.model.lubrication).acts_below_min_separation) stop_at = contact_sigma_limit;
    if (!in.contact_coordinates && c.model.time_limit) stop_at = *c.model.time_limit;
    sundials::check(CVodeSetStopTime(mem.get(), stop_at), "CVodeSetStopTime");
    ++out.stats.restarts;
    watch_events();
  };

  Phase last_phase = Phase::free_approach;
  enter(Phase::free_approach);
  out.stats.restarts = 0;  // the first start is not a restart
  const double far_future = 1e9;
  while (in.phase != Phase::finished) {
    in.last_error.clear();
    const int flag = CVode(mem.get(), cvode_t + far_future, y.get(), &cvode_t, CV_NORMAL);
    sundials::check(flag, "CVode", in.last_error);
    t = in.contact_coordinates ? yv[contact_state::t] : cvode_t;
    const Phase phase = in.phase;
    if (flag == CV_TSTOP_RETURN) {
      accumulate(mem.get(), out.stats);
      const bool creeping = in.contact_coordinates;
      record(creeping ? EventKind::arrest : EventKind::time_limit);
      if (creeping) {
        t = model.from_contact_coordinates(in.frame, state_view);
        in.contact_coordinates = false;
      }
      last_phase = phase;
      in.phase = Phase::finished;
      break;
    }
    if (flag != CV_ROOT_RETURN) {
      throw NumericalError("CVode returned without an event before t = 1e9 s in phase " +
                           std::string(to_string(phase)));
    }
    std::vector<int> found(in.active.size());
    sundials::check(CVodeGetRootInfo(mem.get(), found.data()), "CVodeGetRootInfo");
    std::size_t which = 0;
    while (which < found.size() && found[which] == 0) ++which;
    const EventKind kind = in.active.at(which).kind;
    record(kind);
    if (kind == EventKind::max_overlap) {
      out.max_overlap = -out.events.back().h;
      // changes no force: CVODE goes on without a restart, no longer watching it (an
      // overdamped rebound can keep v within rounding of zero, which CVODE would report as
      // roots too close together)
      in.active.erase(in.active.begin() + static_cast<std::ptrdiff_t>(which));
      watch_events();
      continue;
    }
    accumulate(mem.get(), out.stats);
    last_phase = phase;
    if (in.contact_coordinates) {
      t = model.from_contact_coordinates(in.frame, state_view);
      in.contact_coordinates = false;
    }
    enter(model.next_phase(phase, kind, state_view));
  }

  // Read the outcome from the event list.
  const EventRecord& last = out.events.back();
  out.t_final = last.t;
  out.gap_final = last.h;
  out.rebound = last.kind == EventKind::separation || last.kind == EventKind::rupture;
  out.e = out.rebound ? -last.v / v0 : 0.0;
  const bool approaching = last_phase == Phase::film_approach || last_phase == Phase::free_approach ||
                           last_phase == Phase::cutoff_approach;
  out.signed_outcome =
      signed_outcome_of(out.rebound, out.e, approaching, last.h, model.readout_gap());
  out.v_striker_final = yv[state::v_striker];
  out.v_target_final = yv[state::v_target];
  double t_contact = std::numeric_limits<double>::quiet_NaN();
  for (const EventRecord& ev : out.events) {
    if (ev.kind == EventKind::switch_off && std::isnan(out.closest_gap)) out.closest_gap = ev.h;
    if (ev.kind == EventKind::solid_contact) t_contact = ev.t;
    if (ev.kind == EventKind::contact_end) out.contact_duration = ev.t - t_contact;
  }
  if (std::isnan(out.closest_gap)) out.closest_gap = approaching ? last.h : 0.0;
  const double m_i = mass(c.striker), m_j = mass(c.target);
  out.energy.initial_kinetic = model.initial_kinetic_energy();
  out.energy.final_kinetic = 0.5 * m_i * yv[state::v_striker] * yv[state::v_striker] +
                             0.5 * m_j * yv[state::v_target] * yv[state::v_target];
  out.energy.viscous_work = yv[state::viscous_work];
  out.energy.contact_work = yv[state::contact_work];
  return out;
}

}  // namespace pendular
