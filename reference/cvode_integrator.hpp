#pragma once
/// CVODE (Adams, fixed-point iteration) as an integrator of the collision model's phases, in
/// the shape of an ODE solver's init/step: enter a phase, advance to its next event, read the
/// state, enter the next phase. Each phase restarts CVODE (CVodeReInit): the right-hand side
/// changes discontinuously at every event, and a multistep method must not carry its history
/// across a discontinuity.
///
/// The independent variable is the time t, except in Hertz contact, where it is the Sundman time
/// sigma of ContactFrame and the state is in contact coordinates (see CollisionModel).
#include <cstddef>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include "reference/sundials_raii.hpp"
#include "src/collision_model.hpp"
#include "src/outcome.hpp"

namespace pendular {

/// Why advance() returned.
struct Stop {
  enum class Reason {
    root,       ///< an event of the phase: `event`, at `index` among the watched events
    stop_time,  ///< the phase's stop time (the case's time limit, or a creeping contact's sigma limit)
  };
  Reason reason = Reason::root;
  EventKind event = EventKind::time_limit;
  std::size_t index = 0;
};

/// Dense output requests: the state at each of `times` (ascending, physical time) that falls
/// inside the steps taken, interpolated by CVODE's own polynomial (CVodeGetDky). `next` is the
/// first time not yet reported; `emit` gets the time and the state in time coordinates.
struct DenseOutput {
  std::span<const double> times;
  std::size_t next = 0;
  std::function<void(double t, const State& y)> emit;
  [[nodiscard]] bool pending() const noexcept { return next < times.size(); }
};

class CvodeIntegrator {
 public:
  /// Creates CVODE at the model's initial time and state with relative tolerance rtol and a
  /// budget of max_steps steps per advance() (CVodeSetMaxNumSteps).
  CvodeIntegrator(const CollisionModel& model, double rtol, long max_steps);
  CvodeIntegrator(const CvodeIntegrator&) = delete;  // CVODE holds the address of its user data
  CvodeIntegrator& operator=(const CvodeIntegrator&) = delete;

  /// Starts phase p (not finished) at physical time t from state y in time coordinates (y may
  /// be state() itself): switches to contact coordinates for a Hertz contact, then CVodeReInit,
  /// the absolute tolerances of the coordinates, the stop time, and the phase's events as roots
  /// with their directions.
  void enter(Phase p, double t, std::span<const double> y);
  /// Integrates to the next event or the stop time. With dense output pending, CVODE steps one
  /// step per call (CV_ONE_STEP) so that each step's interpolant can be sampled; the steps
  /// themselves are those of the plain run, only the step budget is counted here instead.
  /// Throws NumericalError with CVODE's diagnosis if the integration fails.
  [[nodiscard]] Stop advance(DenseOutput* dense = nullptr);
  /// Drops the watched event at `index` (as advance() reported it); CVODE goes on without a restart.
  void stop_watching(std::size_t index);
  /// Leaves contact coordinates if in them (state() back to time and displacements).
  void to_time_coordinates();

  /// The state in the current coordinates (contact coordinates in a Hertz contact).
  [[nodiscard]] std::span<double> state() noexcept;
  [[nodiscard]] bool in_contact_coordinates() const noexcept { return in_.contact_coordinates; }
  /// Physical time of the state [s].
  [[nodiscard]] double time() const noexcept { return t_; }
  /// Gap of the state [m] (in contact coordinates -q^4, the overlap from q itself).
  [[nodiscard]] double gap() const noexcept;
  /// CVODE's counters summed over the phases so far; restarts: the phase changes (CVodeReInit
  /// calls after the first start).
  [[nodiscard]] SolverStats stats() const;

 private:
  /// Everything the CVODE callbacks need; exceptions never cross CVODE's C frames.
  struct Integration {
    const CollisionModel* model;
    Phase phase = Phase::free_approach;
    bool contact_coordinates = false;
    ContactFrame frame{};
    std::vector<EventSpec> active;
    /// The phase watches a switch-off: one more root, the switch-off function's rate (its
    /// minima), after the active events (see locate_dipped_switch_off).
    bool guard_switch_off = false;
    std::string last_error;
  };
  static int rhs_callback(realtype t, N_Vector y, N_Vector ydot, void* user_data);
  static int root_callback(realtype t, N_Vector y, realtype* g, void* user_data);
  static void error_callback(int code, const char* module, const char* function, char* msg, void* user_data);

  void watch_events();
  /// At a minimum of the switch-off function g inside the last step: if g <= 0 there, g crossed
  /// zero and back within the step, unseen by CVODE's sign test; moves the state to the first
  /// crossing (bisection on the step's interpolant) and returns true.
  bool locate_dipped_switch_off();
  void set_absolute_tolerances();
  void add_phase_counters(SolverStats& s) const;
  /// Reports the dense output times up to the current time, inside the last step.
  void sample(DenseOutput& dense, double sigma_from);
  [[nodiscard]] State state_at(double cvode_time);

  const CollisionModel& model_;
  double rtol_;
  long max_steps_;
  // declaration order is destruction order reversed: the dense-output vector and CVODE memory go
  // first, the context last
  Integration in_;
  sundials::Context ctx_;
  sundials::NVectorPtr y_;
  sundials::NVectorPtr atol_;
  sundials::NonlinearSolverPtr nls_;
  sundials::CvodeMem mem_;
  sundials::NVectorPtr dky_;  ///< dense output, allocated on first use
  double t_;                  ///< physical time [s]
  double cvode_t_;            ///< CVODE's independent variable: t, or sigma in contact coordinates
  long reinits_ = 0;
  SolverStats finished_phases_;  ///< counters of the phases already left
};

}  // namespace pendular
