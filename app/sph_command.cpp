#include "app/sph_command.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <toml++/toml.h>

#include "reference/reference_solver.hpp"
#include "sph/setups.hpp"
#include "sph/vtk_output.hpp"
#include "src/case_io.hpp"
#include "app/progress.hpp"
#include "src/errors.hpp"
#include "src/io/atomic_file.hpp"
#include "src/io/metadata.hpp"
#include "src/io/table.hpp"
#include "src/toml_text.hpp"

namespace pendular::cli {
namespace {

using std::numbers::pi;

/// The [sph] table of a case file (README, "SPH"): how the film of the case is resolved.
struct SphSettings {
  std::string geometry = "sphere-sphere";  ///< | "sphere-plane" | "rough-plane-3d"
  std::string motion = "free";             ///< | "prescribed"
  std::optional<double> spacing;           ///< dx [m]; default: a sixteenth of the film
  double c0_factor = 600.0;                ///< C0 = c0_factor v0 (the seed's PASIMODO choice)
  double h_ratio = 1.3;
  double delta = 0.1;
  double density_scale = 1.0;              ///< fluid density multiplier (mass scaling)
  std::optional<double> domain_radius;     ///< [m]; default model.domain_radius, else where the gap doubles
  std::optional<double> end_time;          ///< [s]; default: until the gap is stop_gap spacings
  double stop_gap = 5.0;                   ///< [spacings] stop below this gap (SPH does not resolve less)
  std::optional<double> output_interval;   ///< [s] between particle snapshots; default 1/40 of h0 / v0
  double asperity_radius = 0.0;            ///< rough-plane-3d: hemispherical asperities [m] (0: smooth)
  double asperity_pitch = 0.0;             ///< rough-plane-3d: their square grid's pitch [m]
};

double number_of(const toml::node& node, const std::string& field, const std::string& range) {
  if (auto v = node.value<double>()) return *v;
  throw InputError(fmt::format("{} = {} is not a number; allowed: {}", field, toml_text(node), range));
}

void apply_sph_key(SphSettings& s, const std::string& key, const toml::node& node) {
  const std::string field = "sph." + key;
  auto text = [&](const char* allowed) {
    if (auto v = node.value<std::string>()) return *v;
    throw InputError(fmt::format("{} = {} is not a string; allowed: {}", field, toml_text(node), allowed));
  };
  auto number = [&](const char* range) { return number_of(node, field, range); };
  if (key == "geometry") s.geometry = text("sphere-sphere, sphere-plane, rough-plane-3d");
  else if (key == "motion") s.motion = text("free, prescribed");
  else if (key == "spacing") s.spacing = number("0 < spacing <= a quarter of the gap [m]");
  else if (key == "c0_factor") s.c0_factor = number(">= 10");
  else if (key == "h_ratio") s.h_ratio = number("1 <= h_ratio <= 2.5");
  else if (key == "delta") s.delta = number("0 <= delta <= 1");
  else if (key == "density_scale") s.density_scale = number("> 0");
  else if (key == "domain_radius") s.domain_radius = number("4 spacings < domain_radius < radius / 2 [m]");
  else if (key == "end_time") s.end_time = number("> 0 s");
  else if (key == "stop_gap") s.stop_gap = number(">= 1 spacing, below the starting gap");
  else if (key == "output_interval") s.output_interval = number(">= end_time / 1000 [s]");
  else if (key == "asperity_radius") s.asperity_radius = number(">= 0 m");
  else if (key == "asperity_pitch") s.asperity_pitch = number(">= 2 asperity_radius [m]");
  else {
    throw InputError(fmt::format("{} is not a known key; allowed: geometry, motion, spacing, c0_factor, h_ratio, "
                                 "delta, density_scale, domain_radius, end_time, stop_gap, output_interval, "
                                 "asperity_radius, asperity_pitch",
                                 field));
  }
}

void require(bool ok, const std::string& field, double value, const std::string& range) {
  if (!ok) throw InputError(fmt::format("{} = {} is out of range; allowed: {}", field, value, range));
}

/// Everything a run needs, checked before anything is written.
struct SphRun {
  Case c;
  double v0;
  SphSettings settings;
  sph::SphereGapSpec spec;   ///< r-z; for rough-plane-3d the shared sizes (spec3 the rest)
  sph::RoughSphereSpec spec3;
  bool spatial;              ///< rough-plane-3d
  bool sphere_sphere;
  double stop_gap;        ///< [m], sphere to plane / mid-plane
  double end_time;        ///< [s]
  double output_interval; ///< [s]
};

SphRun plan(const Case& c, double v0, const SphSettings& s) {
  if (s.geometry != "sphere-sphere" && s.geometry != "sphere-plane" && s.geometry != "rough-plane-3d") {
    throw InputError("sph.geometry = \"" + s.geometry +
                     "\" is not allowed; allowed: sphere-sphere, sphere-plane, rough-plane-3d");
  }
  if (s.motion != "free" && s.motion != "prescribed") {
    throw InputError("sph.motion = \"" + s.motion + "\" is not allowed; allowed: free, prescribed");
  }
  SphRun run{c, v0, s, {}, {}, s.geometry == "rough-plane-3d", s.geometry == "sphere-sphere", 0.0, 0.0, 0.0};
  if (run.sphere_sphere && (c.striker.radius != c.target.radius || c.striker.density != c.target.density)) {
    throw InputError(fmt::format("sph.geometry = \"sphere-sphere\" needs equal spheres (mid-plane symmetry); "
                                 "target.radius = {} and target.density = {} differ from the striker's",
                                 c.target.radius, c.target.density));
  }
  const double R = c.striker.radius, H0 = c.liquid.film_thickness;
  const double gap = run.sphere_sphere ? 0.5 * H0 : H0;  // sphere to plane or mid-plane
  const double r_star = run.sphere_sphere ? 0.5 * R : R;
  const double dx = s.spacing.value_or(H0 / 16.0);
  require(std::isfinite(dx) && dx > 0.0 && dx <= gap / 4.0, "sph.spacing", dx,
          fmt::format("0 < spacing <= {} m (a quarter of the gap to resolve)", gap / 4.0));
  require(std::isfinite(s.c0_factor) && s.c0_factor >= 10.0, "sph.c0_factor", s.c0_factor, ">= 10");
  require(s.h_ratio >= 1.0 && s.h_ratio <= 2.5, "sph.h_ratio", s.h_ratio, "1 <= h_ratio <= 2.5");
  require(s.delta >= 0.0 && s.delta <= 1.0, "sph.delta", s.delta, "0 <= delta <= 1");
  require(std::isfinite(s.density_scale) && s.density_scale > 0.0, "sph.density_scale", s.density_scale, "> 0");
  require(std::isfinite(s.stop_gap) && s.stop_gap >= 1.0 && s.stop_gap * dx < gap, "sph.stop_gap", s.stop_gap,
          fmt::format("1 <= stop_gap < {} (the starting gap in spacings)", gap / dx));
  const double Rd = s.domain_radius.value_or(c.model.domain_radius.value_or(std::sqrt(2.0 * r_star * H0)));
  require(std::isfinite(Rd) && Rd > 4.0 * dx && Rd < 0.5 * R, "sph.domain_radius", Rd,
          fmt::format("{} < domain_radius < {} m (four spacings to half the sphere radius)", 4.0 * dx, 0.5 * R));
  const double crossing = gap / (run.sphere_sphere ? 0.5 * v0 : v0);
  run.end_time = s.end_time.value_or(10.0 * crossing);
  require(std::isfinite(run.end_time) && run.end_time > 0.0, "sph.end_time", run.end_time, "> 0 s");
  run.output_interval = s.output_interval.value_or(std::max(crossing / 40.0, run.end_time / 1000.0));
  require(std::isfinite(run.output_interval) && run.output_interval >= run.end_time / 1000.0, "sph.output_interval",
          run.output_interval, fmt::format(">= end_time / 1000 = {} s (at most 1000 snapshots)", run.end_time / 1000.0));
  run.stop_gap = s.stop_gap * dx;
  run.spec.fluid = {c.liquid.density * s.density_scale, c.liquid.viscosity, s.c0_factor * v0};
  run.spec.numerics.spacing = dx;
  run.spec.numerics.h_ratio = s.h_ratio;
  run.spec.numerics.delta = s.delta;
  run.spec.radius = R;
  run.spec.gap = gap;
  run.spec.domain_radius = Rd;
  run.spec.speed = run.sphere_sphere ? 0.5 * v0 : v0;
  run.spec.mass = s.motion == "free" ? mass(c.striker) : 0.0;
  run.spec.sphere_sphere = run.sphere_sphere;
  if (!run.spatial && (s.asperity_radius != 0.0 || s.asperity_pitch != 0.0)) {
    throw InputError(fmt::format("sph.asperity_radius = {}, sph.asperity_pitch = {}: asperities need "
                                 "geometry = \"rough-plane-3d\" (r-z cannot hold them)",
                                 s.asperity_radius, s.asperity_pitch));
  }
  if (run.spatial) {
    require(std::isfinite(s.asperity_radius) && s.asperity_radius >= 0.0 && s.asperity_radius < gap,
            "sph.asperity_radius", s.asperity_radius, fmt::format("0 <= asperity_radius < the gap ({} m)", gap));
    if (s.asperity_radius > 0.0) {
      require(std::isfinite(s.asperity_pitch) && s.asperity_pitch >= 2.0 * s.asperity_radius && s.asperity_pitch < Rd,
              "sph.asperity_pitch", s.asperity_pitch,
              fmt::format("{} <= asperity_pitch < domain_radius ({} m)", 2.0 * s.asperity_radius, Rd));
    }
    run.spec3 = sph::RoughSphereSpec{run.spec.fluid, run.spec.numerics, R, gap, Rd, v0,
                                     s.asperity_radius, s.asperity_radius > 0.0 ? s.asperity_pitch : 0.0,
                                     s.motion == "free" ? 0.25 * mass(c.striker) : 0.0};
  }
  return run;
}

nlohmann::json settings_json(const SphRun& r) {
  return {{"geometry", r.settings.geometry},
          {"motion", r.settings.motion},
          {"spacing", r.spec.numerics.spacing},
          {"c0_factor", r.settings.c0_factor},
          {"c0", r.spec.fluid.sound_speed},
          {"h_ratio", r.spec.numerics.h_ratio},
          {"delta", r.spec.numerics.delta},
          {"density_scale", r.settings.density_scale},
          {"fluid_density", r.spec.fluid.density},
          {"domain_radius", r.spec.domain_radius},
          {"end_time", r.end_time},
          {"stop_gap", r.settings.stop_gap},
          {"output_interval", r.output_interval},
          {"asperity_radius", r.settings.asperity_radius},
          {"asperity_pitch", r.settings.asperity_pitch},
          {"time_step", "min(cfl h/(c_max+|v|max), 0.125 h^2/nu, 0.25 sqrt(h/|a|max)), cfl 0.25"}};
}

bool plot_run(const std::filesystem::path& folder) {
  const std::filesystem::path script = folder / "sph.gp";
  {
    std::ofstream gp(script);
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
  if (std::system("command -v gnuplot >/dev/null 2>&1") != 0) {
    fmt::print(stderr, "warning: gnuplot not found; plot script left at {}\n", script.string());
    return false;
  }
  std::string quoted;  // the folder in single quotes, each ' written '\''
  for (char ch : folder.string()) quoted += ch == '\'' ? std::string("'\\''") : std::string(1, ch);
  if (std::system(fmt::format("cd '{}' && gnuplot sph.gp >/dev/null 2>&1", quoted).c_str()) != 0) {
    fmt::print(stderr, "warning: gnuplot failed on {}\n", script.string());
    return false;
  }
  return true;
}

/// The run in D dimensions: r-z (D = 2) or the 3D quarter domain (D = 3, forces times four).
template <int D>
int run_sph(const SphRun& run, const std::filesystem::path& folder, bool quiet, bool json) {
  constexpr int axis = D - 1;
  constexpr double quarters = D == 3 ? 4.0 : 1.0;
  // everything that can refuse the input, before anything is written
  std::optional<Case> reference;  // the reference solver on the same pair and truncated law
  if (run.sphere_sphere && run.spec.mass > 0.0) {
    Case ref = run.c;
    ref.model.lubrication = Lubrication::truncated;
    ref.model.domain_radius = run.spec.domain_radius;
    validate(ref);
    reference = ref;
  }
  std::optional<sph::Solver<D>> built;
  try {
    if constexpr (D == 3) {
      built.emplace(sph::sphere_gap_3d(run.spec3));
    } else {
      built.emplace(sph::sphere_gap(run.spec));
    }
  } catch (const std::invalid_argument& e) {
    throw InputError(fmt::format("[sph]: {}", e.what()));
  } catch (const std::runtime_error& e) {
    throw NumericalError(fmt::format("SPH at the start: {}", e.what()));
  }
  sph::Solver<D>& solver = *built;
  io::make_output_folder(folder);
  const double H_factor = run.sphere_sphere ? 2.0 : 1.0;
  const double r_star = run.sphere_sphere ? 0.5 * run.spec.radius : run.spec.radius;
  std::vector<double> t, gap, speed, force, law, gap_ref, speed_ref;
  auto record = [&](const sph::Solver<D>& s) {
    const sph::RigidBody<D>& sphere = s.body(0);
    const double H = H_factor * (run.spec.gap + sphere.displacement[axis]);
    const double V = -H_factor * sphere.velocity[axis];
    const double h_c = H + run.spec.domain_radius * run.spec.domain_radius / (2.0 * r_star);
    const double cut = H < h_c ? 1.0 - H / h_c : 0.0;
    t.push_back(s.time());
    gap.push_back(H);
    speed.push_back(V);
    force.push_back(quarters * sphere.fluid_force[axis]);
    law.push_back(6.0 * pi * run.c.liquid.viscosity * r_star * r_star * V / H * cut * cut);
    double g_ref = std::numeric_limits<double>::quiet_NaN(), v_ref = g_ref;
    if (reference && s.time() > 0.0) {
      Case at = *reference;
      at.model.time_limit = s.time();
      const Outcome o = solve_reference(at, run.v0);
      g_ref = o.gap_final;
      v_ref = o.v_striker_final - o.v_target_final;
    }
    gap_ref.push_back(g_ref);
    speed_ref.push_back(v_ref);
  };
  std::vector<std::pair<double, std::string>> snapshots;
  auto snapshot = [&](const sph::Solver<D>& s) {
    const std::string name = fmt::format("particles_{:04d}.vtp", snapshots.size());
    sph::write_vtp(folder / name, s);
    snapshots.emplace_back(s.time(), name);
  };
  record(solver);
  snapshot(solver);
  ProgressReporter progress("sph", quiet);
  const double start_gap = run.spec.gap;
  double next_row = run.output_interval / 10.0, next_snapshot = run.output_interval;
  std::string stopped = "end_time";
  while (solver.time() < run.end_time) {
    try {
      solver.step(run.end_time);
    } catch (const std::runtime_error& e) {
      throw NumericalError(fmt::format("SPH after {} steps: {}", solver.statistics().steps, e.what()));
    }
    const double g = run.spec.gap + solver.body(0).displacement[axis];
    if (solver.time() >= next_row) {
      record(solver);
      next_row += run.output_interval / 10.0;
    }
    if (solver.time() >= next_snapshot) {
      snapshot(solver);
      next_snapshot += run.output_interval;
    }
    const double done = std::max(solver.time() / run.end_time, (start_gap - g) / (start_gap - run.stop_gap));
    progress(static_cast<std::size_t>(1000.0 * std::min(done, 1.0)), 1000);
    if (g <= run.stop_gap) {
      stopped = "stop_gap";
      break;
    }
    if (solver.body(0).velocity[axis] >= 0.0 && run.spec.mass > 0.0) {
      stopped = "sphere stopped";
      break;
    }
  }
  record(solver);
  snapshot(solver);
  sph::write_pvd(folder / "particles.pvd", snapshots);

  const sph::SolverStatistics& st = solver.statistics();
  nlohmann::json meta = io::build_metadata();
  meta["command"] = "pendular sph";
  meta["case"] = to_json(run.c);
  meta["case_name"] = run.c.name;
  meta["v0"] = run.v0;
  meta["St"] = stokes_number(run.c, run.v0);
  meta["sph"] = settings_json(run);
  meta["statistics"] = {{"steps", st.steps},
                        {"neighbour_builds", st.neighbour_builds},
                        {"removed_outflow", st.removed},
                        {"particles", solver.particle_count()},
                        {"fluid_particles", solver.fluid_count()},
                        {"last_dt_limits", {{"acoustic", st.limit_acoustic}, {"viscous", st.limit_viscous},
                                            {"force", st.limit_force}}}};
  meta["stopped_by"] = stopped;
  meta["units"] = "SI";
  io::Table table;
  table.metadata = meta;
  table.columns = {
      {"t", "s", "time since the start at the film's edge", t},
      {"gap", "m", "surface gap (sphere-sphere: between the spheres)", gap},
      {"approach_speed", "m/s", "relative approach speed", speed},
      {"force_sph", "N", "fluid force on the sphere along the axis (reaction of the wall pairs)", force},
      {"force_truncated_law", "N", "6 pi mu r*^2 V / h (1 - h/h_c)^2 at this gap and speed", law},
      {"gap_reference", "m", "reference solver, truncated law, same case (free sphere-sphere only)", gap_ref},
      {"approach_speed_reference", "m/s", "reference solver, as gap_reference", speed_ref}};
  io::write_table((folder / "body.csv").string(), table);
  io::write_table((folder / "body.h5").string(), table);
  meta["final"] = {{"t", t.back()}, {"gap", gap.back()}, {"approach_speed", speed.back()},
                   {"force_sph", force.back()}, {"force_truncated_law", law.back()},
                   {"gap_reference", std::isnan(gap_ref.back()) ? nlohmann::json() : nlohmann::json(gap_ref.back())},
                   {"approach_speed_reference",
                    std::isnan(speed_ref.back()) ? nlohmann::json() : nlohmann::json(speed_ref.back())}};
  {
    io::AtomicFile f(folder / "summary.json");
    std::ofstream(f.temp()) << meta.dump(2) << '\n';
    f.commit();
  }
  plot_run(folder);
  if (json) {
    fmt::print("{}\n", meta.dump());
  } else {
    fmt::print("sph: {} steps, {} particles ({} fluid), stopped by {} at t = {:.6g} s\n", st.steps,
               solver.particle_count(), solver.fluid_count(), stopped, t.back());
    fmt::print("gap {:.6g} m, approach speed {:.6g} m/s (reference {:.6g}), force {:.6g} N (truncated law {:.6g})\n",
               gap.back(), speed.back(), speed_ref.back(), force.back(), law.back());
    fmt::print("results in {}/ (body.csv, body.h5, summary.json, particles.pvd, sph.png)\n", folder.string());
  }
  return 0;
}

}  // namespace

void register_sph_command(CLI::App& app) {
  struct Options {
    std::string file;
    std::vector<std::string> sets;
    std::optional<double> v0, St;
    std::string out = "sph-results";
    bool quiet = false, json = false;
  };
  auto o = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand("sph", "SPH of the squeezed film (r-z) for a case's [sph] table; "
                                            "results, ParaView files and the reference cross-check in a folder");
  cmd->add_option("case", o->file, "TOML case file with an optional [sph] table")->required();
  cmd->add_option("--v0", o->v0, "impact speed [m/s]");
  cmd->add_option("--St", o->St, "Stokes number (instead of --v0)");
  cmd->add_option("--set", o->sets, "override a key, table.key=value (sph.* too; repeatable)");
  cmd->add_option("--out", o->out, "output folder (default sph-results)");
  cmd->add_flag("--quiet", o->quiet, "no progress line");
  cmd->add_flag("--json", o->json, "print the summary as one JSON object on stdout");
  cmd->callback([o] {
    SphSettings settings;
    std::vector<std::string> case_sets;
    toml::table file;
    try {
      file = toml::parse_file(o->file);
    } catch (const toml::parse_error& err) {
      throw InputError(fmt::format("case file {}: {} (line {})", o->file, err.description(), err.source().begin.line));
    }
    if (const toml::table* t = file["sph"].as_table()) {
      for (const auto& [k, node] : *t) apply_sph_key(settings, std::string(k.str()), node);
    }
    for (const std::string& s : o->sets) {
      if (s.rfind("sph.", 0) != 0) {
        case_sets.push_back(s);
        continue;
      }
      const Assignment a = parse_assignment(s);
      apply_sph_key(settings, a.key, *a.value.get(a.key));
    }
    const Case c = load_case({o->file, std::nullopt, case_sets});
    if (o->St.has_value() == o->v0.has_value()) throw InputError("give exactly one of --St and --v0");
    const double x = o->St ? *o->St : *o->v0;
    require(std::isfinite(x) && x > 0.0, o->St ? "--St" : "--v0", x, "finite values > 0");
    const double v0 = o->St ? impact_speed(c, *o->St) : *o->v0;
    const SphRun run = plan(c, v0, settings);
    if (run.spatial) {
      run_sph<3>(run, o->out, o->quiet, o->json);
    } else {
      run_sph<2>(run, o->out, o->quiet, o->json);
    }
  });
}

}  // namespace pendular::cli
