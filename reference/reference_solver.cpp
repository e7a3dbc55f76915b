#include "reference/reference_solver.hpp"

#include <algorithm>
#include <optional>
#include <span>

#include "reference/cvode_integrator.hpp"
#include "src/outcome_builder.hpp"

namespace pendular {
namespace {

/// One reference solve: CVODE through the phases, the events into the outcome.
class ReferenceRun {
 public:
  ReferenceRun(const CollisionModel& model, double rtol, long max_steps)
      : model_(model),
        cvode_(model, rtol, max_steps),
        // the reference's read-out: a collision that ended separating or in contact passed
        // through solid contact, so without a switch-off its closest gap is 0; the signed
        // outcome measures against the read-out gap (the rupture distance with a bridge)
        out_(model, {OutcomeRules::ClosestGapFallback::final_gap_if_approaching, model.readout_gap(), rtol}) {}

  /// Runs the phases from the start to the end, sampling the states `dense` asks for.
  void run(DenseOutput* dense) {
    enter(Phase::free_approach);
    while (phase_ != Phase::finished) next_event(dense);
  }

  /// The read-out from the event list: e from the last event's speed if it was a separation
  /// or rupture, the final state from CVODE's, the energy account from the work integrals.
  Outcome finish() {
    const EventRecord& last = out_.events().back();
    const std::span<const double> y = cvode_.state();
    Ending end;
    end.rebound = last.kind == EventKind::separation || last.kind == EventKind::rupture;
    end.e = end.rebound ? -last.v / model_.v0() : 0.0;
    end.approaching = last_phase_ == Phase::film_approach || last_phase_ == Phase::free_approach ||
                      last_phase_ == Phase::cutoff_approach;
    end.t = last.t;
    end.gap = last.h;
    end.v_striker = y[state::v_striker];
    end.v_target = y[state::v_target];
    end.viscous_work = y[state::viscous_work];
    end.contact_work = y[state::contact_work];
    return out_.finish(end, cvode_.stats());
  }

  /// The state where the solve ended (time coordinates), and its gap as the outcome reports it.
  [[nodiscard]] ReferenceSample final_sample(double t) {
    State y{};
    const std::span<const double> s = cvode_.state();
    std::copy(s.begin(), s.end(), y.begin());
    return {t, out_.events().back().h, y};
  }

 private:
  void record(EventKind kind) { out_.event(kind, cvode_.time(), cvode_.gap(), model_.approach_speed(cvode_.state())); }

  /// Enters phase p: applies zero-length phases and a time limit that fell inside a contact,
  /// then (re)starts CVODE in the phase that runs.
  void enter(Phase p) {
    while (auto now = model_.immediate(p, cvode_.state())) {
      record(now->kind);
      p = now->next;
    }
    const std::optional<double>& time_limit = model_.collision_case().model.time_limit;
    if (p != Phase::finished && !model_.uses_contact_coordinates(p) && time_limit && cvode_.time() >= *time_limit) {
      record(EventKind::time_limit);  // the limit fell inside a contact, which was completed
      p = Phase::finished;
    }
    phase_ = p;
    if (p != Phase::finished) cvode_.enter(p, cvode_.time(), cvode_.state());
  }

  /// Integrates the running phase to its next event and acts on it.
  void next_event(DenseOutput* dense) {
    const Stop stop = cvode_.advance(dense);
    last_phase_ = phase_;
    if (stop.reason == Stop::Reason::stop_time) {
      // in contact coordinates the stop is the sigma limit of a creeping contact
      record(cvode_.in_contact_coordinates() ? EventKind::arrest : EventKind::time_limit);
      cvode_.to_time_coordinates();
      phase_ = Phase::finished;
      return;
    }
    record(stop.event);
    if (stop.event == EventKind::max_overlap) {
      out_.set_max_overlap(-out_.events().back().h);
      // changes no force: CVODE goes on without a restart, no longer watching it (an
      // overdamped rebound can keep v within rounding of zero, which CVODE would report as
      // roots too close together)
      cvode_.stop_watching(stop.index);
      return;
    }
    cvode_.to_time_coordinates();
    enter(model_.next_phase(phase_, stop.event, cvode_.state()));
  }

  const CollisionModel& model_;
  CvodeIntegrator cvode_;
  OutcomeBuilder out_;
  Phase phase_ = Phase::free_approach;
  Phase last_phase_ = Phase::free_approach;  ///< the phase the solve ended in
};

}  // namespace

Outcome solve_reference(const Case& c, double v0, const ReferenceObserver* observer) {
  const CollisionModel model(c, v0);
  ReferenceRun run(model, c.solver.rtol, c.solver.max_steps);
  if (!observer) {
    run.run(nullptr);
    return run.finish();
  }
  DenseOutput dense{observer->times, 0, [&](double t, const State& y) { observer->observe({t, model.gap(y), y}); }};
  run.run(&dense);
  for (; dense.pending(); ++dense.next) observer->observe(run.final_sample(dense.times[dense.next]));
  return run.finish();
}

}  // namespace pendular
