#include "sph/collision_run.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <numbers>
#include <optional>
#include <stdexcept>
#include <utility>

#include <fmt/format.h>

#include "sph/crosscheck.hpp"
#include "sph/vtk_output.hpp"
#include "src/case_io.hpp"
#include "src/errors.hpp"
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

CrossCheck cross_check(const SphRun& run) {
  CrossCheck x{std::nullopt, FreeSphereCase{run.spec, run.v0, run.c.striker.density, run.end_time}};
  if (run.sphere_sphere && run.spec.mass > 0.0) {
    Case ref = run.c;
    ref.model.lubrication = Lubrication::truncated;
    ref.model.domain_radius = run.spec.domain_radius;
    validate(ref);
    x.reference = ref;
  }
  return x;
}

/// The solver of the plan; the set-up's own exceptions become InputError (it refuses the plan)
/// and NumericalError (the initial state is not finite).
template <int D>
Solver<D> build_solver(const SphRun& run) {
  try {
    if constexpr (D == 3) {
      return Solver<D>(sphere_gap_3d(run.spec3));
    } else {
      return Solver<D>(sphere_gap(run.spec));
    }
  } catch (const std::invalid_argument& e) {
    throw InputError(fmt::format("[sph]: {}", e.what()));
  } catch (const std::runtime_error& e) {
    throw NumericalError(fmt::format("SPH at the start: {}", e.what()));
  }
}

/// The sphere now, with the truncated law (the reference columns are filled after the run).
template <int D>
BodyRow body_row(const SphRun& run, const Solver<D>& s) {
  constexpr int axis = D - 1;
  constexpr double quarters = D == 3 ? 4.0 : 1.0;
  const double H_factor = run.sphere_sphere ? 2.0 : 1.0;
  const double r_star = run.sphere_sphere ? 0.5 * run.spec.radius : run.spec.radius;
  const RigidBody<D>& sphere = s.body(0);
  BodyRow row;
  row.t = s.time();
  row.gap = H_factor * (run.spec.gap + sphere.displacement[axis]);
  row.approach_speed = -H_factor * sphere.velocity[axis];
  const double h_c = row.gap + run.spec.domain_radius * run.spec.domain_radius / (2.0 * r_star);
  const double cut = row.gap < h_c ? 1.0 - row.gap / h_c : 0.0;
  row.force_sph = quarters * sphere.fluid_force[axis];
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
                    const RunProgress& progress) {
  constexpr int axis = D - 1;
  const double start_gap = run.spec.gap;
  double next_row = run.output_interval / 10.0, next_snapshot = run.output_interval;
  while (solver.time() < run.end_time) {
    try {
      solver.step(run.end_time);
    } catch (const std::runtime_error& e) {
      throw NumericalError(fmt::format("SPH after {} steps: {}", solver.statistics().steps, e.what()));
    }
    const double g = run.spec.gap + solver.body(0).displacement[axis];
    if (solver.time() >= next_row) {
      rows.push_back(body_row(run, solver));
      next_row += run.output_interval / 10.0;
    }
    if (solver.time() >= next_snapshot) {
      snapshot(folder, solver, snapshots);
      next_snapshot += run.output_interval;
    }
    const double done = std::max(solver.time() / run.end_time, (start_gap - g) / (start_gap - run.stop_gap));
    if (progress) progress(static_cast<std::size_t>(1000.0 * std::min(done, 1.0)), 1000);
    if (g <= run.stop_gap) return "stop_gap";
    if (solver.body(0).velocity[axis] >= 0.0 && run.spec.mass > 0.0) return "sphere stopped";
  }
  return "end_time";
}

nlohmann::json number_or_null(double x) { return std::isnan(x) ? nlohmann::json() : nlohmann::json(x); }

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

/// The film force against the gap and the approach speed against time, SPH and the laws.
void plot_run(const std::filesystem::path& folder) {
  {
    std::ofstream gp(folder / "sph.gp");
    gp << "# SPH film force and approach, written by pendular sph; run: gnuplot sph.gp\n"
          "set datafile separator ','\nset datafile commentschars '#'\n"
          "set terminal pngcairo size 1200,500\nset output 'sph.png'\nset multiplot layout 1,2\n"
          "set xlabel 'gap [um]'\nset ylabel 'force on the sphere [N]'\nset logscale y\nset key top right\n"
          "plot 'body.csv' every ::1 using ($2*1e6):4 with lines title 'SPH', "
          "'' every ::1 using ($2*1e6):5 with lines dt 2 title 'truncated lubrication law'\n"
          "unset logscale y\nset xlabel 'time [ms]'\nset ylabel 'approach speed [m/s]'\n"
          "plot 'body.csv' every ::1 using ($1*1e3):3 with lines title 'SPH', "
          "'' every ::1 using ($1*1e3):7 with lines dt 2 title 'reference solver (truncated law)'\n"
          "unset multiplot\n";
  }
  io::run_gnuplot(folder, "sph.gp");
}

/// The run in D dimensions: r-z (D = 2) or the 3D quarter domain (D = 3, forces times four).
template <int D>
CollisionRunResult run_in(const SphRun& run, const std::filesystem::path& folder, const RunProgress& progress) {
  // everything that can refuse the input, before anything is written
  const CrossCheck x = cross_check(run);
  Solver<D> solver = build_solver<D>(run);
  io::make_output_folder(folder);
  CollisionRunResult r;
  std::vector<std::pair<double, std::string>> snapshots;
  r.rows.push_back(body_row(run, solver));
  snapshot(folder, solver, snapshots);
  r.stopped_by = advance(run, folder, solver, r.rows, snapshots, progress);
  r.rows.push_back(body_row(run, solver));
  snapshot(folder, solver, snapshots);
  fill_reference(x, r.rows);
  write_pvd(folder / "particles.pvd", snapshots);
  r.summary = summary_json(run, solver, r.stopped_by);
  r.steps = solver.statistics().steps;
  r.particles = solver.particle_count();
  r.fluid_particles = solver.fluid_count();
  write_results(folder, r);
  plot_run(folder);
  return r;
}

}  // namespace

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
      {"approach_speed_reference", "m/s", "reference solver, as gap_reference", &BodyRow::approach_speed_reference}};
  return schema;
}

CollisionRunResult run_collision(const SphRun& run, const std::filesystem::path& folder, const RunProgress& progress) {
  return run.spatial ? run_in<3>(run, folder, progress) : run_in<2>(run, folder, progress);
}

}  // namespace pendular::sph
