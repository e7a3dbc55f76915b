#include "reference/cvode_integrator.hpp"

#include <algorithm>
#include <cmath>

#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include "reference/cvode_counters.hpp"

namespace pendular {
namespace {

/// Sundman time after which a washino contact counts as creeping (see enter()).
constexpr double contact_sigma_limit = 1e4;

/// advance() asks CVODE for the state this far beyond the phase start [s or sigma]: further
/// than any phase lasts, so that CVODE returns at an event or the stop time.
constexpr double far_future = 1e9;

}  // namespace

int CvodeIntegrator::rhs_callback(realtype /*t*/, N_Vector y, N_Vector ydot, void* user_data) {
  auto* in = static_cast<Integration*>(user_data);
  const std::span<const double> state_view{N_VGetArrayPointer(y), state::size};
  const std::span<double> rate{N_VGetArrayPointer(ydot), state::size};
  if (in->contact_coordinates)
    in->model->contact_rhs(in->frame, state_view, rate);
  else
    in->model->rhs(in->phase, state_view, rate);
  return 0;
}

int CvodeIntegrator::root_callback(realtype t, N_Vector y, realtype* g, void* user_data) {
  auto* in = static_cast<Integration*>(user_data);
  const std::span<const double> state_view{N_VGetArrayPointer(y), state::size};
  for (std::size_t i = 0; i < in->active.size(); ++i) {
    g[i] = in->contact_coordinates ? in->model->contact_event_value(in->frame, in->active[i].kind, state_view)
                                   : in->model->event_value(in->phase, in->active[i].kind, t, state_view);
  }
  if (in->guard_switch_off) g[in->active.size()] = in->model->switch_off_rate(state_view);
  return 0;
}

void CvodeIntegrator::error_callback(int /*code*/, const char* module, const char* function, char* msg,
                                     void* user_data) {
  auto* in = static_cast<Integration*>(user_data);
  try {
    in->last_error = std::string(module) + "::" + function + ": " + msg;
  } catch (...) {  // never throw through CVODE
  }
}

CvodeIntegrator::CvodeIntegrator(const CollisionModel& model, double rtol, long max_steps)
    : model_(model),
      rtol_(rtol),
      max_steps_(max_steps),
      in_{&model, Phase::free_approach, false, {}, {}, false, {}},
      y_(sundials::check_ptr(N_VNew_Serial(state::size, ctx_), "N_VNew_Serial")),
      atol_(sundials::check_ptr(N_VNew_Serial(state::size, ctx_), "N_VNew_Serial")),
      nls_(sundials::check_ptr(SUNNonlinSol_FixedPoint(y_.get(), 0, ctx_), "SUNNonlinSol_FixedPoint")),
      mem_(sundials::check_ptr(CVodeCreate(CV_ADAMS, ctx_), "CVodeCreate")),
      t_(model.initial_time()),
      cvode_t_(t_) {
  const State y0 = model.initial_state();
  std::copy(y0.begin(), y0.end(), N_VGetArrayPointer(y_.get()));
  set_absolute_tolerances();
  sundials::check(CVodeSetErrHandlerFn(mem_.get(), error_callback, &in_), "CVodeSetErrHandlerFn");
  sundials::check(CVodeInit(mem_.get(), rhs_callback, t_, y_.get()), "CVodeInit");
  sundials::check(CVodeSetUserData(mem_.get(), &in_), "CVodeSetUserData");
  sundials::check(CVodeSVtolerances(mem_.get(), rtol_, atol_.get()), "CVodeSVtolerances");
  sundials::check(CVodeSetNonlinearSolver(mem_.get(), nls_.get()), "CVodeSetNonlinearSolver");
  sundials::check(CVodeSetMaxNumSteps(mem_.get(), max_steps_), "CVodeSetMaxNumSteps");
}

std::span<double> CvodeIntegrator::state() noexcept { return {N_VGetArrayPointer(y_.get()), state::size}; }

double CvodeIntegrator::gap() const noexcept {
  const double* y = N_VGetArrayPointer(y_.get());
  if (in_.contact_coordinates) {
    const double q = y[contact_state::q];
    return -q * q * q * q;
  }
  return model_.gap(std::span<const double>{y, state::size});
}

/// Absolute tolerances per state component, scaled from rtol by the problem's own sizes: the
/// smallest gap that matters (or, in contact coordinates, the Hertz scales), v0, and the
/// initial kinetic energy.
void CvodeIntegrator::set_absolute_tolerances() {
  const CollisionModel& model = model_;
  const double h0 = model.film_thickness();
  const double h_min0 = model.min_separation(model.v0());
  const double length = 1e-3 * std::min(h0, h_min0 > 0.0 ? h_min0 : h0);
  double* a = N_VGetArrayPointer(atol_.get());
  if (in_.contact_coordinates) {
    a[contact_state::q] = 1e-3 * rtol_ * std::pow(in_.frame.length, 0.25);
    a[contact_state::t] = 1e-3 * rtol_ * in_.frame.time;
  } else {
    a[state::x_striker] = a[state::x_target] = rtol_ * length;
  }
  a[state::v_striker] = a[state::v_target] = 1e-3 * rtol_ * model.v0();
  a[state::viscous_work] = a[state::contact_work] = 1e-3 * rtol_ * model.initial_kinetic_energy();
}

void CvodeIntegrator::watch_events() {
  std::vector<int> directions;
  for (const EventSpec& e : in_.active) directions.push_back(e.direction);
  if (in_.guard_switch_off) directions.push_back(+1);  // the rate rising through zero: a minimum of g
  sundials::check(CVodeRootInit(mem_.get(), static_cast<int>(directions.size()), root_callback), "CVodeRootInit");
  sundials::check(CVodeSetRootDirection(mem_.get(), directions.data()), "CVodeSetRootDirection");
}

void CvodeIntegrator::enter(Phase p, double t, std::span<const double> y) {
  const std::span<double> own = state();
  if (y.data() != own.data()) std::copy(y.begin(), y.end(), own.begin());
  if (reinits_ > 0) add_phase_counters(finished_phases_);  // CVodeReInit zeroes CVODE's counters
  in_.phase = p;
  in_.contact_coordinates = model_.uses_contact_coordinates(p);
  t_ = t;
  if (in_.contact_coordinates) {
    in_.frame = model_.contact_frame(t, own);
    model_.to_contact_coordinates(in_.frame, t, own);
    cvode_t_ = 0.0;
  } else {
    cvode_t_ = t;
  }
  const auto events = model_.events(p);
  in_.active.assign(events.begin(), events.end());
  in_.guard_switch_off =
      !in_.contact_coordinates && std::any_of(in_.active.begin(), in_.active.end(),
                                              [](const EventSpec& e) { return e.kind == EventKind::switch_off; });
  sundials::check(CVodeReInit(mem_.get(), cvode_t_, y_.get()), "CVodeReInit");
  set_absolute_tolerances();
  sundials::check(CVodeSVtolerances(mem_.get(), rtol_, atol_.get()), "CVodeSVtolerances");
  // In contact the clock is sigma; a normal contact lasts about 10 units of it. A washino
  // rebound that its c v / h_min overdamps creeps back (d(delta)/dt ~ -delta^{3/2}, q ~
  // sigma^{-1/5}) and never ends: past contact_sigma_limit it counts as arrested in contact.
  const Case& c = model_.collision_case();
  double stop_at = 1e300;
  if (in_.contact_coordinates && traits(c.model.lubrication).acts_below_min_separation) stop_at = contact_sigma_limit;
  if (!in_.contact_coordinates && c.model.time_limit) stop_at = *c.model.time_limit;
  sundials::check(CVodeSetStopTime(mem_.get(), stop_at), "CVodeSetStopTime");
  ++reinits_;
  watch_events();
}

Stop CvodeIntegrator::advance(DenseOutput* dense) {
  const bool stepwise = dense != nullptr && dense->pending();
  const double tout = cvode_t_ + far_future;
  const Phase phase = in_.phase;
  double* y = N_VGetArrayPointer(y_.get());
  for (long steps = 1;; ++steps) {
    const double from = cvode_t_;
    in_.last_error.clear();
    const int flag = CVode(mem_.get(), tout, y_.get(), &cvode_t_, stepwise ? CV_ONE_STEP : CV_NORMAL);
    sundials::check(flag, "CVode", in_.last_error);
    t_ = in_.contact_coordinates ? y[contact_state::t] : cvode_t_;
    if (stepwise) sample(*dense, from);
    if (flag == CV_TSTOP_RETURN) return {Stop::Reason::stop_time, EventKind::time_limit, 0};
    if (flag == CV_ROOT_RETURN) {
      std::vector<int> found(in_.active.size() + (in_.guard_switch_off ? 1 : 0));
      sundials::check(CVodeGetRootInfo(mem_.get(), found.data()), "CVodeGetRootInfo");
      std::size_t which = 0;
      while (which < in_.active.size() && found[which] == 0) ++which;
      if (which < in_.active.size()) return {Stop::Reason::root, in_.active[which].kind, which};
      // only the guard: a minimum of the switch-off function
      if (locate_dipped_switch_off()) {
        const auto at = std::find_if(in_.active.begin(), in_.active.end(),
                                     [](const EventSpec& e) { return e.kind == EventKind::switch_off; });
        return {Stop::Reason::root, EventKind::switch_off, static_cast<std::size_t>(at - in_.active.begin())};
      }
      continue;  // the film's gap stayed above h_min: on to the next event
    }
    if (!stepwise || cvode_t_ >= tout) {
      throw NumericalError("CVode returned without an event before t = 1e9 s in phase " +
                           std::string(to_string(phase)));
    }
    // one step at a time: CVODE's own budget counts per call, so it is counted here
    if (steps >= max_steps_) {
      throw NumericalError("CVode failed: " + std::to_string(max_steps_) + " steps (solver.max_steps) in phase " +
                           std::string(to_string(phase)) + " without reaching an event");
    }
  }
}

bool CvodeIntegrator::locate_dipped_switch_off() {
  const std::span<double> y = state();
  if (model_.event_value(in_.phase, EventKind::switch_off, t_, y) > 0.0) return false;
  // g > 0 where the step began (CVODE saw no crossing), g <= 0 at its minimum: the first
  // crossing lies between, on the interpolant of the last step
  double step_end = 0.0, step = 0.0;
  sundials::check(CVodeGetCurrentTime(mem_.get(), &step_end), "CVodeGetCurrentTime");
  sundials::check(CVodeGetLastStep(mem_.get(), &step), "CVodeGetLastStep");
  double lo = step_end - step, hi = cvode_t_;
  auto g_at = [&](double t) { return model_.event_value(in_.phase, EventKind::switch_off, t, state_at(t)); };
  if (!(g_at(lo) > 0.0)) hi = lo;  // not bracketed (the step began at or below zero): its start
  for (int it = 0; it < 200; ++it) {
    const double mid = 0.5 * (lo + hi);
    if (mid <= lo || mid >= hi) break;
    (g_at(mid) > 0.0 ? lo : hi) = mid;
  }
  const State at = state_at(hi);
  std::copy(at.begin(), at.end(), y.begin());
  cvode_t_ = t_ = hi;
  return true;
}

State CvodeIntegrator::state_at(double cvode_time) {
  if (!dky_) dky_.reset(sundials::check_ptr(N_VNew_Serial(state::size, ctx_), "N_VNew_Serial"));
  sundials::check(CVodeGetDky(mem_.get(), cvode_time, 0, dky_.get()), "CVodeGetDky");
  const double* d = N_VGetArrayPointer(dky_.get());
  State s{};
  std::copy(d, d + state::size, s.begin());
  return s;
}

/// The interpolant of the last step covers [from, cvode_t_] (CVodeGetDky is valid on the last
/// step). In time coordinates a sample time is CVODE's variable itself; in contact coordinates
/// the time is the state component t(sigma), increasing with sigma, and the sigma of a sample
/// is found by bisection on the interpolant. A time before `from` (only before the solve's
/// start) gets the state at `from`.
void CvodeIntegrator::sample(DenseOutput& dense, double from) {
  while (dense.pending() && dense.times[dense.next] <= t_) {
    const double ts = dense.times[dense.next];
    State y{};
    if (!in_.contact_coordinates) {
      y = state_at(std::max(ts, from));
    } else {
      double lo = from, hi = cvode_t_;
      for (int it = 0; it < 200; ++it) {
        const double mid = 0.5 * (lo + hi);
        if (mid <= lo || mid >= hi) break;
        (state_at(mid)[contact_state::t] < ts ? lo : hi) = mid;
      }
      y = state_at(hi);
      model_.from_contact_coordinates(in_.frame, y);
    }
    dense.emit(ts, y);
    ++dense.next;
  }
}

void CvodeIntegrator::stop_watching(std::size_t index) {
  in_.active.erase(in_.active.begin() + static_cast<std::ptrdiff_t>(index));
  watch_events();
}

void CvodeIntegrator::to_time_coordinates() {
  if (!in_.contact_coordinates) return;
  t_ = model_.from_contact_coordinates(in_.frame, state());
  in_.contact_coordinates = false;
}

/// Adds the counters of the running phase (CVODE counts from the last CVodeReInit).
void CvodeIntegrator::add_phase_counters(SolverStats& s) const { sundials::add_counters(mem_.get(), s); }

SolverStats CvodeIntegrator::stats() const {
  SolverStats s = finished_phases_;
  if (reinits_ > 0) add_phase_counters(s);
  s.restarts = reinits_ > 0 ? reinits_ - 1 : 0;  // the first start is not a restart
  return s;
}

}  // namespace pendular
