#include "sph/collision_run.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <limits>
#include <memory>
#include <numbers>
#include <optional>
#include <stdexcept>
#include <utility>

#include <fmt/format.h>

#include <omp.h>

#include "reference/compressible_film.hpp"
#include "reference/reference_solver.hpp"
#include "sph/collision_walls.hpp"
#include "sph/crosscheck.hpp"
#include "sph/field_frames.hpp"
#include "sph/json_number.hpp"
#include "sph/tait.hpp"
#include "sph/flow_sections.hpp"
#include "src/collision_model.hpp"
#include "src/outcome.hpp"
#include "sph/vtk_output.hpp"
#include "src/case_io.hpp"
#include "pendular/errors.hpp"
#include "src/io/atomic_file.hpp"
#include "src/io/gnuplot.hpp"
#include "src/io/metadata.hpp"

namespace pendular::sph {
namespace {

using std::numbers::pi;

/// The reference solver's side of the cross-check: the same pair and film under the truncated
/// law at the run's domain radius (a free sphere-sphere run only; none otherwise).
struct CrossCheck {
  std::optional<Case> reference;
  FreeSphereCase free_sphere;
};

/// The case with the film the SPH resolves: the truncated law at the run's domain radius, the
/// rest of the model (contact law, damping, minimum separation) the case's own.
Case matched_case(const SphRun& run) {
  Case ref = run.c;
  ref.model.lubrication = Lubrication::truncated;
  ref.model.domain_radius = run.spec.domain_radius;
  validate(ref);
  return ref;
}

CrossCheck cross_check(const SphRun& run) {
  CrossCheck x{std::nullopt, FreeSphereCase{run.spec, run.v0, run.c.striker.density, run.end_time}};
  if (run.sphere_sphere && run.spec.mass > 0.0) x.reference = matched_case(run);
  return x;
}

bool collision_stage(const SphRun& run) { return run.settings.stage == SphStage::collision; }

/// The solver of the plan; the set-up's own exceptions become InputError (it refuses the plan)
/// and NumericalError (the initial state is not finite).
template <int D>
Solver<D> build_solver(const SphRun& run, const std::shared_ptr<long>& thin_removed) {
  try {
    if constexpr (D == 3) {
      if (!run.rough_pair()) return Solver<D>(sphere_gap_3d(run.spec3));
      System<3> system = rough_sphere_pair_3d(run.pair3);
      add_collision_physics(run, system, thin_removed);
      return Solver<D>(std::move(system));
    } else {
      System<2> system = sphere_gap(run.spec);
      add_collision_physics(run, system, thin_removed);
      return Solver<D>(std::move(system));
    }
  } catch (const std::invalid_argument& e) {
    throw InputError(fmt::format("[sph]: {}", e.what()));
  } catch (const std::runtime_error& e) {
    throw NumericalError(fmt::format("SPH at the start: {}", e.what()));
  }
}

template <int D>
double max_fluid_pressure(const Solver<D>& s) {
  double p = -std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < s.fluid_count(); ++i) p = std::max(p, s.pressure(i));
  return p;
}

/// The mean pressure of the fluid within `radius` of the axis (0 when none is there).
template <int D>
double centre_pressure(const Solver<D>& s, double radius) {
  double sum = 0.0;
  int n = 0;
  for (std::size_t i = 0; i < s.fluid_count(); ++i) {
    if (s.position(i).template head<D - 1>().norm() < radius) {
      sum += s.pressure(i);
      ++n;
    }
  }
  return n > 0 ? sum / n : 0.0;
}

/// The sphere now, with the truncated law (the reference columns are filled after the run).
template <int D>
BodyRow body_row(const SphRun& run, const Solver<D>& s) {
  constexpr int axis = D - 1;
  constexpr double quarters = D == 3 ? 4.0 : 1.0;
  const double r_star = run.sphere_sphere ? 0.5 * run.spec.radius : run.spec.radius;
  const RigidBody<D>& sphere = s.body(0);
  const PairMotion motion = pair_motion(run, s.system().bodies);
  BodyRow row;
  row.t = s.time();
  row.gap = motion.gap;
  row.approach_speed = -motion.rate;
  const double h_c = row.gap + run.spec.domain_radius * run.spec.domain_radius / (2.0 * r_star);
  const double cut = row.gap < h_c ? 1.0 - row.gap / h_c : 0.0;
  row.force_sph = quarters * sphere.fluid_force[axis];
  row.force_contact = quarters * sphere.contact_force[axis];
  row.max_pressure = max_fluid_pressure(s);
  row.force_truncated_law =
      6.0 * pi * run.c.liquid.viscosity * r_star * r_star * row.approach_speed / row.gap * cut * cut;
  row.gap_reference = row.approach_speed_reference = std::numeric_limits<double>::quiet_NaN();
  return row;
}

/// The reference columns of every row after t = 0, from one reference solve sampled at the rows'
/// times (its dense output), instead of one solve from t = 0 per row.
void fill_reference(const CrossCheck& x, std::vector<BodyRow>& rows) {
  if (!x.reference) return;
  std::vector<double> times;
  for (const BodyRow& row : rows) {
    if (row.t > 0.0) times.push_back(row.t);
  }
  if (times.empty()) return;
  const std::vector<FreeSphereState> ref = reference_states(*x.reference, x.free_sphere, times);
  std::size_t k = 0;
  for (BodyRow& row : rows) {
    if (!(row.t > 0.0)) continue;
    row.gap_reference = ref[k].gap;
    row.approach_speed_reference = ref[k].approach_speed;
    ++k;
  }
}

/// The particles now, as one more snapshot of the series.
template <int D>
void snapshot(const std::filesystem::path& folder, const Solver<D>& s,
              std::vector<std::pair<double, std::string>>& snapshots) {
  const std::string name = fmt::format("particles_{:04d}.vtp", snapshots.size());
  write_vtp(folder / name, s);
  snapshots.emplace_back(s.time(), name);
}

/// Steps to the end time, recording every tenth of an output interval and snapshotting every
/// interval, until the gap reaches the stop gap or a free sphere stops. Returns what stopped it.
template <int D>
std::string advance(const SphRun& run, const std::filesystem::path& folder, Solver<D>& solver,
                    std::vector<BodyRow>& rows, std::vector<std::pair<double, std::string>>& snapshots,
                    FieldFrames<D>& frames, const RunProgress& progress) {
  constexpr int axis = D - 1;
  const double start_gap = run.spec.gap;
  const WallCheck<D> check_walls(run);
  double next_row = run.output_interval / 10.0, next_snapshot = run.output_interval;
  while (solver.time() < run.end_time) {
    try {
      solver.step(run.end_time);
    } catch (const std::runtime_error& e) {
      throw NumericalError(fmt::format("SPH after {} steps: {}", solver.statistics().steps, e.what()));
    }
    check_walls(solver);
    const double g = run.spec.gap + solver.body(0).displacement[axis];
    if (solver.time() >= next_row) {
      rows.push_back(body_row(run, solver));
      next_row += run.output_interval / 10.0;
    }
    if (solver.time() >= next_snapshot) {
      snapshot(folder, solver, snapshots);
      next_snapshot += run.output_interval;
    }
    if (frames.enabled()) {  // a pass over the fluid a step only for a run that writes frames
      const double surface_gap = pair_motion(run, solver.system().bodies).gap;
      frames.observe(solver, surface_gap, surface_gap - tip_reach(run), false, max_fluid_pressure(solver));
    }
    const double done = std::max(solver.time() / run.end_time, (start_gap - g) / (start_gap - run.stop_gap));
    if (progress) progress(static_cast<std::size_t>(1000.0 * std::min(done, 1.0)), 1000);
    if (g <= run.stop_gap) return "stop_gap";
    if (solver.body(0).velocity[axis] >= 0.0 && run.spec.mass > 0.0) return "sphere stopped";
  }
  return "end_time";
}

/// The collision stage: steps from film contact through solid contact and rebound until the gap
/// is back at h0 (rebound: e from the separation speed there, interpolated between the steps
/// around it), the pair arrests (agglomerated: the relative speed below 1e-3 v0 after a
/// separation exceeded it, or, before any separation, below it for a tenth of a film crossing
/// h0/v0: a film that has stopped the pair lets it creep on ever slower, and any rebound from
/// there would be below 1e-3), it parts too slowly (agglomerated, e below sph.parting_floor: out
/// of contact, below the floor, and no faster after a tenth of a crossing; its speed then is
/// e_bound) or end_time. The default end time bounds only the approach and
/// contact (a pair not parting by then is agglomerated); a parting pair runs on to its exit or
/// arrest, which comes within h0 / (1e-3 v0) = 1000 crossings. A given end_time reached while the pair parts leaves
/// the outcome open ("separating", no e). Records rows and snapshots (at most 1000, and the last)
/// as advance() does, and for the 3D rough pair its flow sections.
template <int D>
std::string advance_collision(const SphRun& run, const std::filesystem::path& folder, Solver<D>& solver,
                              std::vector<BodyRow>& rows, std::vector<std::pair<double, std::string>>& snapshots,
                              FieldFrames<D>& frames, const RunProgress& progress, CollisionReadout& out) {
  const double h0 = run.c.liquid.film_thickness, v0 = run.v0, reach = tip_reach(run);
  const double arrest = 1e-3 * v0;
  const bool instantaneous = run.c.model.contact == ContactLaw::instantaneous;
  const WallCheck<D> check_walls(run);
  FlowSections flow(run, folder);
  auto motion = [&] { return pair_motion(run, solver.system().bodies); };
  double next_row = run.output_interval / 10.0, next_snapshot = run.output_interval, shown = 0.0;
  bool separating = false;
  // the approach arrests once the pair has moved at most 1e-3 v0 for this long without parting
  // (a Hertz turnaround passes below that speed in about a microsecond)
  const double arrest_time = 0.1 * h0 / v0;
  double slow_since = std::numeric_limits<double>::quiet_NaN();
  const double parting_floor = run.settings.parting_floor * v0;
  double slow_parting_since = std::numeric_limits<double>::quiet_NaN(), slow_parting_speed = 0.0;
  const bool end_time_given = run.settings.end_time.has_value();
  auto bounded = [&] { return end_time_given || !separating; };
  out.closest_gap = motion().gap;
  out.peak_pressure = -std::numeric_limits<double>::infinity();
  while (!bounded() || solver.time() < run.end_time) {
    const double t_before = solver.time();
    const PairMotion before = motion();
    try {
      solver.step(bounded() ? run.end_time : std::numeric_limits<double>::infinity());
    } catch (const std::runtime_error& e) {
      throw NumericalError(fmt::format("SPH after {} steps: {}", solver.statistics().steps, e.what()));
    }
    check_walls(solver);
    if (instantaneous && motion().gap <= reach && motion().rate < 0.0) instantaneous_rebound(run, solver);
    const PairMotion now = motion();
    const double h = now.gap, v_sep = now.rate, p_max = max_fluid_pressure(solver);
    if (separating) {
      out.peak_exit_pressure = std::fmax(out.peak_exit_pressure, p_max);  // NaN until the first
    } else {
      out.peak_centre_pressure =
          std::max(out.peak_centre_pressure, centre_pressure(solver, 2.0 * run.spec.numerics.spacing));
      if (p_max > out.peak_pressure) {
        out.peak_pressure = p_max;
        out.peak_pressure_gap = h;
        out.peak_pressure_time = solver.time();
      }
    }
    const double contact = h - reach;
    out.closest_gap = std::min(out.closest_gap, h);
    out.max_overlap = std::max(out.max_overlap, -contact);
    if (contact < 0.0) out.contact_duration += solver.time() - t_before;
    if constexpr (D == 3) {
      if (!separating) flow.observe(solver, h);
    }
    if (solver.time() >= next_row) {
      rows.push_back(body_row(run, solver));
      next_row += run.output_interval / 10.0;
    }
    if (solver.time() >= next_snapshot && snapshots.size() < 1000) {
      snapshot(folder, solver, snapshots);
      next_snapshot += run.output_interval;
    }
    frames.observe(solver, h, contact, separating, p_max);  // the flag the peak above was kept by
    if (v_sep > arrest) separating = true;
    // a half for the approach (to contact), a half for the separation (back to h0), or the time
    const double done = std::max(bounded() ? solver.time() / run.end_time : 0.0,
                                 separating ? 0.5 + 0.5 * std::clamp(h / h0, 0.0, 1.0) : 0.5 * (1.0 - h / h0));
    shown = std::max(shown, std::min(done, 1.0));
    if (progress) progress(static_cast<std::size_t>(1000.0 * shown), 1000);
    if (separating && h >= h0) {
      const double w = (h0 - before.gap) / (h - before.gap);
      out.e = (before.rate + w * (v_sep - before.rate)) / v0;
      out.rebound = true;
      flow.plot();
      return "film exit";
    }
    if (std::abs(v_sep) > arrest) {
      slow_since = std::numeric_limits<double>::quiet_NaN();
    } else if (std::isnan(slow_since)) {
      slow_since = solver.time();
    }
    if ((separating && v_sep <= arrest) || solver.time() - slow_since >= arrest_time) {  // NaN: false
      flow.plot();
      return "arrest";
    }
    // a slow parting: out of contact, slower than the floor, and no faster after a tenth of a
    // film crossing than when it went below it (the window restarts if it speeds up): the
    // compressed film has given back what it held, and what is left only holds the pair back
    const bool slow = separating && contact > 0.0 && v_sep < parting_floor;
    if (!slow) {
      slow_parting_since = std::numeric_limits<double>::quiet_NaN();
    } else if (std::isnan(slow_parting_since) || v_sep > slow_parting_speed) {
      slow_parting_since = solver.time();
      slow_parting_speed = v_sep;
    } else if (solver.time() - slow_parting_since >= arrest_time) {
      out.e_bound = v_sep / v0;
      flow.plot();
      return "slow parting";
    }
  }
  flow.plot();
  out.separating_at_end = separating;
  return "end_time";
}

/// The summary (summary.json) of a finished run.
template <int D>
nlohmann::json summary_json(const SphRun& run, const Solver<D>& solver, const std::string& stopped) {
  const SolverStatistics& st = solver.statistics();
  nlohmann::json meta = io::build_metadata();
  meta["command"] = "pendular sph";
  meta["case"] = to_json(run.c);
  meta["case_name"] = run.c.name;
  meta["v0"] = run.v0;
  meta["St"] = stokes_number(run.c, run.v0);
  meta["sph"] = settings_json(run);
  meta["statistics"] = {
      {"steps", st.steps},
      {"neighbour_builds", st.neighbour_builds},
      {"removed_outflow", st.removed},
      {"particles", solver.particle_count()},
      {"fluid_particles", solver.fluid_count()},
      {"last_dt_limits", {{"acoustic", st.limit_acoustic}, {"viscous", st.limit_viscous}, {"force", st.limit_force}}}};
  meta["stopped_by"] = stopped;
  meta["units"] = "SI";
  return meta;
}

/// body.csv and body.h5 (with the summary as metadata), then summary.json with the final row.
void write_results(const std::filesystem::path& folder, CollisionRunResult& r) {
  const io::Table table = io::row_table(r.rows, body_schema(), r.summary);
  io::write_table((folder / "body.csv").string(), table);
  io::write_table((folder / "body.h5").string(), table);
  const BodyRow& last = r.rows.back();
  r.summary["final"] = {{"t", last.t},
                        {"gap", last.gap},
                        {"approach_speed", last.approach_speed},
                        {"force_sph", last.force_sph},
                        {"force_truncated_law", last.force_truncated_law},
                        {"gap_reference", number_or_null(last.gap_reference)},
                        {"approach_speed_reference", number_or_null(last.approach_speed_reference)}};
  io::AtomicFile f(folder / "summary.json");
  std::ofstream(f.temp()) << r.summary.dump(2) << '\n';
  f.commit();
}

/// The approach (force against gap, speed against time, SPH and the laws) or the collision (gap
/// and the forces against time, SPH and the reference on the matched model; the peak pressure).
void plot_run(const std::filesystem::path& folder, bool collision) {
  {
    std::ofstream gp(folder / "sph.gp");
    gp << "# SPH film force and approach, written by pendular sph; run: gnuplot sph.gp\n"
          "set datafile separator ','\nset datafile commentschars '#'\n";
    if (!collision) {
      gp << "set terminal pngcairo size 1200,500\nset encoding utf8\nset output 'sph.png'\nset multiplot layout 1,2\n"
            "set xlabel 'gap [µm]'\nset ylabel 'force on the sphere [N]'\nset logscale y\nset key top right\n"
            "plot 'body.csv' every ::1 using ($2*1e6):4 with lines title 'SPH', "
            "'' every ::1 using ($2*1e6):5 with lines dt 2 title 'truncated lubrication law'\n"
            "unset logscale y\nset xlabel 'time [ms]'\nset ylabel 'approach speed [m/s]'\n"
            "plot 'body.csv' every ::1 using ($1*1e3):3 with lines title 'SPH', "
            "'' every ::1 using ($1*1e3):7 with lines dt 2 title 'reference solver (truncated law)'\n"
            "unset multiplot\n";
    } else {
      gp << "set terminal pngcairo size 1500,450\nset encoding utf8\nset output 'sph.png'\nset multiplot layout 1,3\n"
            "set xlabel 'time [ms]'\nset key top right\n"
            "set ylabel 'gap [µm]'\n"
            "plot 'body.csv' every ::1 using ($1*1e3):($2*1e6) with lines title 'SPH', "
            "'' every ::1 using ($1*1e3):($6*1e6) with lines dt 2 title 'reference (matched model)'\n"
            "set ylabel 'force on the sphere [N]'\n"
            "plot 'body.csv' every ::1 using ($1*1e3):4 with lines title 'SPH film', "
            "'' every ::1 using ($1*1e3):9 with lines title 'solid contact'\n"
            "set ylabel 'largest film pressure [MPa]'\n"
            "plot 'body.csv' every ::1 using ($1*1e3):($8*1e-6) with lines title 'SPH'\n"
            "unset multiplot\n";
    }
  }
  io::run_gnuplot(folder, "sph.gp");
}

/// Where the SPH force on the approach first falls 10 % below the truncated law, below half the
/// starting gap (above it the start-up and the law's O(h / r) terms dominate); NaN if it never does.
double force_departure_gap(const std::vector<BodyRow>& rows, double h0) {
  for (const BodyRow& row : rows) {
    if (row.approach_speed <= 0.0) break;  // the approach is over
    if (row.gap < 0.5 * h0 && row.force_sph < 0.9 * row.force_truncated_law) return row.gap;
  }
  return std::numeric_limits<double>::quiet_NaN();
}

/// The compressible Reynolds film of the run's fluid (its Tait stiffness, cavitation floor and
/// start, the run's domain radius): what the SPH film tends to as its spacing goes to zero at this
/// sound speed. Smooth spheres only (no film solution over rings).
nlohmann::json compressible_film_reference(const SphRun& run) {
  const std::string what =
      "compressible Reynolds film at the SPH fluid's Tait stiffness and cavitation floor (its limit as dx -> 0)";
  try {
    const double B = TaitEquation{run.spec.fluid.density, run.spec.fluid.sound_speed}.stiffness();
    CompressibleFilmSpec s = compressible_film_of(matched_case(run), B);
    s.cavitation_pressure = run.settings.cavitation_pressure;
    s.lubrication_start = run.spec.lubrication_start;
    const CompressibleFilmResult r = solve_compressible_film(s, run.v0);
    return {{"model", what},
            {"e", r.outcome == "rebound" || r.outcome == "agglomerated" ? nlohmann::json(r.e) : nlohmann::json()},
            {"outcome", r.outcome},
            {"closest_gap", r.closest_gap},
            {"contact_speed", number_or_null(r.contact_speed)},
            {"peak_pressure", r.peak_pressure},
            {"peak_density_ratio", r.peak_density_ratio},
            {"peak_recoil_speed", r.peak_recoil_speed},
            {"stiffness", B},
            {"cells", s.cells},
            {"steps", r.stats.steps}};
  } catch (const std::exception& e) {
    return {{"model", what}, {"error", e.what()}};
  }
}

/// The reference solver on the matched models: the case's own minimum separation; the glass
/// transition at the SPH's peak pressure, and at its peak central pressure; a constant h_min where the SPH force left
/// the law; none (h_min 1 nm, the rigid incompressible film); the case's with the cavitation effect at the SPH's
/// floor; and, for smooth spheres, the compressible film of the SPH's own fluid.
nlohmann::json matched_references(const SphRun& run, const CollisionReadout& o) {
  nlohmann::json out = nlohmann::json::object();
  const Case base = matched_case(run);
  auto solve = [&](const std::string& name, const std::string& what, Case c) {
    try {
      validate(c);
      const Outcome ref = solve_reference(c, run.v0);
      out[name] = {{"model", what},
                   {"e", ref.e},
                   {"outcome", outcome_label(ref)},
                   {"closest_gap", ref.closest_gap},
                   {"min_separation", std::string(to_string(c.model.min_separation))},
                   {"glass_transition_pressure", c.model.glass_transition_pressure},
                   {"roughness", c.model.roughness}};
    } catch (const std::exception& e) {
      out[name] = {{"model", what}, {"error", e.what()}};
    }
  };
  solve("case", "truncated law at the SPH domain radius, the case's contact and minimum separation", base);
  if (o.peak_pressure > 0.0) {
    Case gt = base;
    gt.model.min_separation = MinSeparation::glass_transition;
    gt.model.glass_transition_pressure = o.peak_pressure;
    solve("glass_transition_at_peak_pressure", "glass transition with P_gt = the SPH's peak film pressure", gt);
  }
  if (o.peak_centre_pressure > 0.0) {
    Case gt = base;
    gt.model.min_separation = MinSeparation::glass_transition;
    gt.model.glass_transition_pressure = o.peak_centre_pressure;
    solve("glass_transition_at_peak_centre_pressure",
          "glass transition with P_gt = the SPH film's peak central pressure (no single-particle spikes)", gt);
  }
  if (std::isfinite(o.force_departure_gap) && o.force_departure_gap < run.c.liquid.film_thickness) {
    Case hm = base;
    hm.model.min_separation = MinSeparation::constant;
    hm.model.roughness = o.force_departure_gap;
    solve("constant_at_force_departure", "constant h_min = the gap where the SPH force fell 10 % below the law", hm);
  }
  if (run.settings.thin_film == ThinFilm::remove) {
    Case thin = base;
    thin.model.min_separation = MinSeparation::constant;
    thin.model.roughness = gap_factor(run) * run.settings.thin_film_gap * run.spec.numerics.spacing;
    solve("constant_at_thin_film_gap", "constant h_min = the gap below which the SPH removes the film", thin);
    if (run.settings.cavitation_pressure < 0.0) {
      thin.model.effects.cavitation = -1.0 / run.settings.cavitation_pressure;
      solve("constant_at_thin_film_gap_with_cavitation",
            "constant h_min = the SPH's thin-film gap, and the cavitation effect at the SPH's floor", thin);
    }
  }
  if (tip_reach(run) > 0.0) {
    Case tips = base;
    tips.model.min_separation = MinSeparation::constant;
    tips.model.roughness = tip_reach(run);
    solve("constant_at_tip_contact", "constant h_min = the surface gap at which the rings' or asperities' tips touch",
          tips);
  }
  if (tip_reach(run) == 0.0) out["compressible_film"] = compressible_film_reference(run);
  Case none = base;
  none.model.min_separation = MinSeparation::constant;
  none.model.roughness = 1e-9;
  solve("rigid_film", "no minimum separation (h_min = 1 nm): the rigid incompressible film", none);
  if (run.settings.cavitation_pressure < 0.0) {
    Case cav = base;
    cav.model.effects.cavitation = -1.0 / run.settings.cavitation_pressure;
    solve("case_with_cavitation", "the case's model with the cavitation effect at p_c = the SPH's floor", cav);
  }
  return out;
}

/// The collision stage's keys of the summary.
void add_collision_summary(const SphRun& run, const CollisionReadout& o, nlohmann::json& summary) {
  summary["e"] = o.separating_at_end ? nlohmann::json() : nlohmann::json(o.e);
  summary["outcome"] = collision_outcome(o);
  summary["peak_pressure"] = o.peak_pressure;
  summary["peak_pressure_gap"] = o.peak_pressure_gap;
  summary["peak_pressure_time"] = o.peak_pressure_time;
  summary["peak_centre_pressure"] = o.peak_centre_pressure;
  summary["peak_exit_pressure"] = number_or_null(o.peak_exit_pressure);
  summary["e_bound"] = number_or_null(o.e_bound);
  summary["closest_gap"] = o.closest_gap;
  summary["max_overlap"] = o.max_overlap;
  summary["contact_duration"] = o.contact_duration;
  summary["removed_thin_film"] = o.removed_thin_film;
  summary["force_departure_gap"] = number_or_null(o.force_departure_gap);
  summary["readout"] = "e = separation speed at the film's exit (gap back at h0) / v0, as the reference solver";
  if (run.sphere_sphere) summary["reference"] = matched_references(run, o);
}

/// The run in D dimensions: r-z (D = 2) or the 3D quarter domain (D = 3, forces times four).
template <int D>
CollisionRunResult run_in(const SphRun& run, const std::filesystem::path& folder, const RunProgress& progress) {
  // everything that can refuse the input, before anything is written
  const CrossCheck x = cross_check(run);
  const auto started = std::chrono::steady_clock::now();
  auto thin_removed = std::make_shared<long>(0);
  omp_set_num_threads(run.threads);
  Solver<D> solver = build_solver<D>(run, thin_removed);
  io::make_output_folder(folder);
  CollisionRunResult r;
  std::vector<std::pair<double, std::string>> snapshots;
  FieldFrames<D> frames(run, folder, pair_motion(run, solver.system().bodies).gap);
  r.rows.push_back(body_row(run, solver));
  snapshot(folder, solver, snapshots);
  if (collision_stage(run)) {
    CollisionReadout o;
    r.stopped_by = advance_collision(run, folder, solver, r.rows, snapshots, frames, progress, o);
    o.removed_thin_film = static_cast<double>(*thin_removed);
    r.collision = o;
  }
  if (!r.collision) r.stopped_by = advance(run, folder, solver, r.rows, snapshots, frames, progress);
  r.rows.push_back(body_row(run, solver));
  snapshot(folder, solver, snapshots);
  frames.finish(solver);
  fill_reference(x, r.rows);
  write_pvd(folder / "particles.pvd", snapshots);
  r.summary = summary_json(run, solver, r.stopped_by);
  if (r.collision) {
    r.collision->force_departure_gap = force_departure_gap(r.rows, run.c.liquid.film_thickness);
    add_collision_summary(run, *r.collision, r.summary);
  }
  r.summary["wall_s"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  r.steps = solver.statistics().steps;
  r.particles = solver.particle_count();
  r.fluid_particles = solver.fluid_count();
  write_results(folder, r);
  plot_run(folder, r.collision.has_value());
  return r;
}

}  // namespace

std::string collision_outcome(const CollisionReadout& o) {
  if (o.rebound) return "rebound";
  return o.separating_at_end ? "separating" : "agglomerated";
}

const io::RowSchema<BodyRow>& body_schema() {
  static const io::RowSchema<BodyRow> schema = {
      {"t", "s", "time since the start at the film's edge", &BodyRow::t},
      {"gap", "m", "surface gap (sphere-sphere: between the spheres)", &BodyRow::gap},
      {"approach_speed", "m/s", "relative approach speed", &BodyRow::approach_speed},
      {"force_sph", "N", "fluid force on the sphere along the axis (reaction of the wall pairs)", &BodyRow::force_sph},
      {"force_truncated_law", "N", "6 pi mu r*^2 V / h (1 - h/h_c)^2 at this gap and speed",
       &BodyRow::force_truncated_law},
      {"gap_reference", "m", "reference solver, truncated law, same case (free sphere-sphere only)",
       &BodyRow::gap_reference},
      {"approach_speed_reference", "m/s", "reference solver, as gap_reference (after its end: its final state)",
       &BodyRow::approach_speed_reference},
      {"max_pressure", "Pa", "the largest fluid pressure now (gauge)", &BodyRow::max_pressure},
      {"force_contact", "N", "solid contact force on the sphere along the axis (the case's contact law)",
       &BodyRow::force_contact}};
  return schema;
}

CollisionRunResult run_collision(const SphRun& run, const std::filesystem::path& folder, const RunProgress& progress) {
  return run.spatial ? run_in<3>(run, folder, progress) : run_in<2>(run, folder, progress);
}

}  // namespace pendular::sph
