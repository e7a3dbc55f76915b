/// The library interface (include/pendular/pendular.hpp) on the layers below it: every call goes
/// through the same checks and solvers as the program's commands, in the same order, so that the
/// numbers and the messages are the program's.
#include "pendular/pendular.hpp"

#include <algorithm>
#include <utility>

#include "pendular/version.hpp"
#include "src/case_io.hpp"
#include "src/presets.hpp"
#include "sweep/critical.hpp"
#include "sweep/request.hpp"
#include "sweep/solve.hpp"
#include "sweep/sweep.hpp"

namespace pendular::api {

/// The validated case and the source it was built from (a change rebuilds it from the source,
/// so that a `set` is checked exactly as the program's `--set`).
struct Case::Data {
  CaseSource source;
  pendular::Case value;
};

namespace {

Case::Data build(CaseSource source) {
  pendular::Case value = load_case(source);
  return {std::move(source), std::move(value)};
}

SolverKind kind_of(Solver s) {
  switch (s) {
    case Solver::reference: return SolverKind::reference;
    case Solver::closed_form: return SolverKind::closed_form;
    case Solver::dem: return SolverKind::dem;
  }
  return SolverKind::reference;
}

pendular::DemOptions dem_options(const DemOptions& d) { return {d.dt, d.stride, d.readout, d.scheme}; }

Collision collision_of(const Outcome& o) {
  Collision r;
  r.St = o.St;
  r.Ca = o.Ca;
  r.v0 = o.v0;
  r.e = o.e;
  r.outcome = outcome_label(o);
  r.v_striker_final = o.v_striker_final;
  r.v_target_final = o.v_target_final;
  r.t_final = o.t_final;
  r.contact_duration = o.contact_duration;
  r.max_overlap = o.max_overlap;
  r.closest_gap = o.closest_gap;
  r.signed_outcome = o.signed_outcome;
  r.energy_residual = o.energy.relative_residual();
  for (const EventRecord& ev : o.events) r.events.push_back({std::string(to_string(ev.kind)), ev.t, ev.h, ev.v});
  r.stats = {o.stats.steps,
             o.stats.rhs_evals,
             o.stats.root_evals,
             o.stats.error_test_failures,
             o.stats.nonlinear_iterations,
             o.stats.nonlinear_convergence_failures,
             o.stats.restarts,
             o.rtol};
  return r;
}

/// The case a solve runs on and the impact speed, checked as `collide` checks them.
struct Prepared {
  pendular::Case value;
  SolverKind solver;
  double v0;
};

Prepared prepare(const Case& c, Impact impact, Solver solver, const DemOptions& dem) {
  const SolverKind kind = kind_of(solver);
  pendular::Case value = apply_dem_options(c.data().value, dem_options(dem), kind);
  const bool from_St = impact.given == Impact::Given::St;
  const double v0 = impact_speed_from(value, from_St ? std::optional(impact.value) : std::nullopt,
                                      from_St ? std::nullopt : std::optional(impact.value));
  check_dem_step(value, kind, v0);
  return {std::move(value), kind, v0};
}

}  // namespace

std::string version() { return std::string(build::version) + " (" + build::git_revision + ")"; }

std::vector<std::string> preset_names() {
  std::vector<std::string> names;
  for (const Preset& p : presets()) names.emplace_back(p.name);
  return names;
}

Case::Case() : data_(std::make_shared<const Data>(build({}))) {}
Case::Case(std::shared_ptr<const Data> data) : data_(std::move(data)) {}

Case Case::preset(const std::string& name) { return load(name, "", {}); }

Case Case::from_file(const std::string& path) { return load("", path, {}); }

Case Case::load(const std::string& preset, const std::string& file, const std::vector<std::string>& sets) {
  CaseSource source;
  if (!preset.empty()) source.preset = preset;
  if (!file.empty()) source.file = file;
  source.sets = sets;
  return Case(std::make_shared<const Data>(build(std::move(source))));
}

Case Case::set(const std::string& key, const std::string& value) const {
  CaseSource source = data_->source;
  source.sets.push_back(key + "=" + value);
  return Case(std::make_shared<const Data>(build(std::move(source))));
}

std::string Case::name() const { return data_->value.name; }
std::string Case::json() const { return to_json(data_->value).dump(2); }
double Case::stokes_number(double v0) const { return pendular::stokes_number(data_->value, v0); }
double Case::impact_speed(double St) const { return pendular::impact_speed(data_->value, St); }

Solver parse_solver(const std::string& name) {
  switch (pendular::parse_solver(name)) {
    case SolverKind::reference: return Solver::reference;
    case SolverKind::closed_form: return Solver::closed_form;
    case SolverKind::dem: return Solver::dem;
  }
  return Solver::reference;
}

Collision collide(const Case& c, Impact impact, Solver solver, const DemOptions& dem) {
  const Prepared p = prepare(c, impact, solver, dem);
  return collision_of(solve(p.value, p.v0, p.solver));
}

std::string collide_json(const Case& c, Impact impact, Solver solver, const DemOptions& dem) {
  const Prepared p = prepare(c, impact, solver, dem);
  return solve_json(p.value, solve(p.value, p.v0, p.solver), p.solver).dump(2);
}

std::vector<Collision> table(const Case& c, const std::vector<double>& values, Impact::Given given, Solver solver,
                             const DemOptions& dem) {
  const SolverKind kind = kind_of(solver);
  const pendular::Case value = apply_dem_options(c.data().value, dem_options(dem), kind);
  const bool from_St = given == Impact::Given::St;
  if (values.empty()) throw InputError(std::string(from_St ? "--St" : "--v0") + " is empty");
  check_sweep_fits(values.size(), from_St ? "--St" : "--v0");
  const std::vector<double> speeds = impact_speeds(value, values, from_St);
  check_dem_step(value, kind, *std::max_element(speeds.begin(), speeds.end()));
  std::vector<Collision> rows;
  rows.reserve(speeds.size());
  for (const Outcome& o : sweep(value, speeds, kind)) rows.push_back(collision_of(o));
  return rows;
}

Critical critical(const Case& c, Solver solver, double rel_tol, const DemOptions& dem) {
  const SolverKind kind = kind_of(solver);
  const pendular::Case value = apply_dem_options(c.data().value, dem_options(dem), kind);
  check_critical_tolerance(rel_tol);
  const CriticalResult r = find_critical(value, kind, rel_tol);
  return {r.St_c, r.v0_c, r.solves, r.iterations, r.bracket_lo, r.bracket_hi, r.rel_tol};
}

}  // namespace pendular::api
