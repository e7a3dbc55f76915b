#include "reference/reference_solver.hpp"

#include <cmath>
#include <exception>
#include <limits>
#include <vector>

#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include "reference/sundials_raii.hpp"

namespace pendular {
namespace {

/// Everything the CVODE callbacks need; exceptions never cross CVODE's C frames.
struct Integration {
  const CollisionModel* model;
  Phase phase;
  std::vector<EventSpec> active;
  std::string last_error;
};

int rhs_callback(realtype /*t*/, N_Vector y, N_Vector ydot, void* user_data) {
  auto* in = static_cast<Integration*>(user_data);
  in->model->rhs(in->phase, {N_VGetArrayPointer(y), state::size},
                 {N_VGetArrayPointer(ydot), state::size});
  return 0;
}

int root_callback(realtype t, N_Vector y, realtype* g, void* user_data) {
  auto* in = static_cast<Integration*>(user_data);
  const std::span<const double> state_view{N_VGetArrayPointer(y), state::size};
  for (std::size_t i = 0; i < in->active.size(); ++i) {
    g[i] = in->model->event_value(in->active[i].kind, t, state_view);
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
/// smallest gap that matters, v0, and the initial kinetic energy.
void set_absolute_tolerances(const CollisionModel& model, double rtol, N_Vector atol) {
  const double h0 = model.film_thickness();
  const double h_min0 = model.min_separation(model.v0());
  const double length = 1e-3 * std::min(h0, h_min0 > 0.0 ? h_min0 : h0);
  double* a = N_VGetArrayPointer(atol);
  a[state::x_striker] = a[state::x_target] = rtol * length;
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

  Integration in{&model, Phase::free_approach, {}, {}};
  sundials::Context ctx;
  sundials::NVectorPtr y(sundials::check_ptr(N_VNew_Serial(state::size, ctx), "N_VNew_Serial"));
  sundials::NVectorPtr atol(sundials::check_ptr(N_VNew_Serial(state::size, ctx), "N_VNew_Serial"));
  sundials::NonlinearSolverPtr nls(
      sundials::check_ptr(SUNNonlinSol_FixedPoint(y.get(), 0, ctx), "SUNNonlinSol_FixedPoint"));
  sundials::CvodeMem mem(sundials::check_ptr(CVodeCreate(CV_ADAMS, ctx), "CVodeCreate"));

  const State y0 = model.initial_state();
  std::copy(y0.begin(), y0.end(), N_VGetArrayPointer(y.get()));
  double t = model.initial_time();
  set_absolute_tolerances(model, rtol, atol.get());

  sundials::check(CVodeSetErrHandlerFn(mem.get(), error_callback, &in), "CVodeSetErrHandlerFn");
  sundials::check(CVodeInit(mem.get(), rhs_callback, t, y.get()), "CVodeInit");
  sundials::check(CVodeSetUserData(mem.get(), &in), "CVodeSetUserData");
  sundials::check(CVodeSVtolerances(mem.get(), rtol, atol.get()), "CVodeSVtolerances");
  sundials::check(CVodeSetNonlinearSolver(mem.get(), nls.get()), "CVodeSetNonlinearSolver");
  sundials::check(CVodeSetMaxNumSteps(mem.get(), 1000000), "CVodeSetMaxNumSteps");
  if (c.model.time_limit) {
    sundials::check(CVodeSetStopTime(mem.get(), *c.model.time_limit), "CVodeSetStopTime");
  }

  Outcome out;
  out.v0 = v0;
  out.St = stokes_number(c, v0);
  out.Ca = capillary_number(c, v0);
  out.rtol = rtol;
  out.closest_gap = std::numeric_limits<double>::quiet_NaN();
  double* yv = N_VGetArrayPointer(y.get());
  const std::span<double> state_view{yv, state::size};
  auto record = [&](EventKind kind) {
    out.events.push_back({kind, t, model.gap(state_view), model.approach_speed(state_view)});
  };

  // Enters a phase: applies zero-length phases, then (re)starts CVODE with its events.
  auto enter = [&](Phase p) {
    while (auto now = model.immediate(p, state_view)) {
      record(now->kind);
      p = now->next;
    }
    in.phase = p;
    if (p == Phase::finished) return;
    const auto events = model.events(p);
    in.active.assign(events.begin(), events.end());
    std::vector<int> directions;
    for (const EventSpec& e : in.active) directions.push_back(e.direction);
    sundials::check(CVodeReInit(mem.get(), t, y.get()), "CVodeReInit");
    ++out.stats.restarts;
    sundials::check(CVodeRootInit(mem.get(), static_cast<int>(in.active.size()), root_callback),
                    "CVodeRootInit");
    sundials::check(CVodeSetRootDirection(mem.get(), directions.data()), "CVodeSetRootDirection");
  };

  Phase last_phase = Phase::free_approach;
  enter(Phase::free_approach);
  out.stats.restarts = 0;  // the first start is not a restart
  const double far_future = 1e9;
  while (in.phase != Phase::finished) {
    in.last_error.clear();
    const int flag = CVode(mem.get(), far_future, y.get(), &t, CV_NORMAL);
    sundials::check(flag, "CVode", in.last_error);
    const Phase phase = in.phase;
    if (flag == CV_TSTOP_RETURN) {
      accumulate(mem.get(), out.stats);
      record(EventKind::time_limit);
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
      out.max_overlap = -model.gap(state_view);
      continue;  // changes no force: CVODE goes on without a restart
    }
    accumulate(mem.get(), out.stats);
    last_phase = phase;
    enter(model.next_phase(phase, kind, state_view));
  }

  // Read the outcome from the event list.
  const EventRecord& last = out.events.back();
  out.t_final = last.t;
  out.gap_final = last.h;
  out.rebound = last.kind == EventKind::separation;
  out.e = out.rebound ? -last.v / v0 : 0.0;
  const bool approaching = last_phase == Phase::film_approach || last_phase == Phase::free_approach ||
                           last_phase == Phase::cutoff_approach;
  out.signed_outcome =
      signed_outcome_of(out.rebound, out.e, approaching, last.h, model.film_thickness());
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
