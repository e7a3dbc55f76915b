#include "app/commands.hpp"

#include <algorithm>
#include <iostream>
#include <memory>

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include "sweep/critical.hpp"
#include "sweep/request.hpp"
#include "sweep/sweep.hpp"
#include "app/compare_command.hpp"
#include "app/distributed_sweep.hpp"
#include "app/export_command.hpp"
#include "app/main_job.hpp"
#include "app/option_checks.hpp"
#include "app/progress.hpp"
#include "app/sph_command.hpp"
#include "app/validation_commands.hpp"
#include "app/verify.hpp"
#include "dem/dem.hpp"
#include "pendular/errors.hpp"
#include "src/io/atomic_file.hpp"
#include "src/io/metadata.hpp"
#include "src/presets.hpp"

namespace pendular::cli {
namespace {

/// Options shared by the subcommands that solve a case.
struct CaseOptions {
  std::optional<std::string> file, preset;
  std::vector<std::string> sets;
  std::string solver = "reference";
  bool json = false;
  DemOptions dem;

  void add_to(CLI::App& cmd) {
    cmd.add_option("--dt", dem.dt,
                   "DEM time step [s], 1e-12 to 1e-3 and at most a tenth of the Hertz contact time (default 1e-8)");
    cmd.add_option("--stride", dem.stride, "DEM output stride in steps, 1 or more (default 1000)");
    cmd.add_option("--readout", dem.readout, "DEM read-out: paper | film-exit (default paper)");
    cmd.add_option("--scheme", dem.scheme, "DEM scheme: plain | event-aware (default plain)");
    cmd.add_option("--case", file, "TOML case file (docs/case-file.md; default: the built-in default case)");
    cmd.add_option("--preset", preset, "built-in preset (see `pendular presets`)");
    cmd.add_option("--set", sets, "override a case key, table.key=value (repeatable; ranges in docs/case-file.md)");
    cmd.add_option("--solver", solver, "reference | closed-form | dem (default reference)");
    cmd.add_flag("--json", json, "print one JSON object on stdout (default: text)");
  }
  /// The case with the DEM options applied, validated.
  [[nodiscard]] Case load() const {
    return apply_dem_options(load_case({file, preset, sets}), dem, parse_solver(solver));
  }
};

void print_outcome_text(const Case& c, const Outcome& o) {
  fmt::print("case {}: St = {:.10g}, v0 = {:.10g} m/s, Ca = {:.4g}\n", c.name, o.St, o.v0, o.Ca);
  fmt::print("outcome: {}, e = {:.12f}\n", outcome_label(o), o.e);
  fmt::print("final velocities: striker {:.12g} m/s, target {:.12g} m/s\n", o.v_striker_final, o.v_target_final);
  fmt::print("{:>14} {:>22} {:>22} {:>22}\n", "event", "t [s]", "h [m]", "v [m/s]");
  for (const EventRecord& ev : o.events) {
    fmt::print("{:>14} {:>22.15g} {:>22.15g} {:>22.15g}\n", to_string(ev.kind), ev.t, ev.h, ev.v);
  }
  fmt::print("contact duration {:.6g} s, max overlap {:.6g} m, closest gap {:.6g} m\n", o.contact_duration,
             o.max_overlap, o.closest_gap);
  fmt::print("energy: KE0 {:.6g} J, viscous {:.6g} J, contact {:.6g} J, residual {:.2e} of KE0\n",
             o.energy.initial_kinetic, o.energy.viscous_work, o.energy.contact_work, o.energy.relative_residual());
  fmt::print("solver: rtol {:.1e}, {} steps, {} rhs, {} root evaluations, {} error-test failures\n", o.rtol,
             o.stats.steps, o.stats.rhs_evals, o.stats.root_evals, o.stats.error_test_failures);
}

void add_collide(CLI::App& app) {
  auto opts = std::make_shared<CaseOptions>();
  auto St = std::make_shared<std::optional<double>>();
  auto v0 = std::make_shared<std::optional<double>>();
  CLI::App* cmd = app.add_subcommand("collide", "solve one collision");
  opts->add_to(*cmd);
  cmd->add_option("--St", *St, "Stokes number (Eq. 2), > 0, its v0 in range as for --v0");
  cmd->add_option("--v0", *v0, kImpactSpeedHelp);
  cmd->callback([opts, St, v0] {
    const SolverKind solver = parse_solver(opts->solver);
    const Case c = opts->load();
    const double speed = impact_speed_from(c, *St, *v0);
    check_dem_step(c, solver, speed);
    const Outcome o = solve(c, speed, solver);
    if (opts->json) {
      std::cout << solve_json(c, o, solver).dump(2) << '\n';
    } else {
      print_outcome_text(c, o);
    }
  });
}

void add_table(CLI::App& app) {
  auto opts = std::make_shared<CaseOptions>();
  auto St = std::make_shared<std::optional<std::string>>();
  auto v0 = std::make_shared<std::optional<std::string>>();
  auto out = std::make_shared<std::string>();
  auto log = std::make_shared<bool>(false);
  CLI::App* cmd = app.add_subcommand("table", "e(St) table to CSV or HDF5");
  opts->add_to(*cmd);
  cmd->add_option("--St", *St, "Stokes numbers: start:stop:count (count 2 to 1e7) or a comma list, each > 0");
  cmd->add_option("--v0", *v0,
                  "impact speeds [m/s]: start:stop:count (count 2 to 1e7) or a comma list, each as for collide --v0");
  cmd->add_flag("--log", *log, "log spacing for start:stop:count (default: linear)");
  cmd->add_option("--out", *out, "output file, .csv or .h5 (written whole or not at all)")->required();
  cmd->callback([opts, St, v0, out, log] {
    const SolverKind solver = parse_solver(opts->solver);
    const Case c = opts->load();
    io::table_format(*out);  // reject a bad extension or an unwritable path before any solve
    io::check_output_file(*out, "--out");
    if (St->has_value() == v0->has_value()) throw InputError("give exactly one of --St and --v0");
    std::vector<double> speeds = St->has_value() ? parse_values(**St, *log, "--St") : parse_values(**v0, *log, "--v0");
    check_sweep_fits(speeds.size(), St->has_value() ? "--St" : "--v0");
    speeds = impact_speeds(c, std::move(speeds), St->has_value());
    check_dem_step(c, solver, *std::max_element(speeds.begin(), speeds.end()));
    const Ranks& ranks = Ranks::world();
    ProgressReporter progress("table", !ranks.root());
    const auto rows = distributed_sweep(c, speeds, solver, std::ref(progress), ranks);
    if (!ranks.root()) return;  // the root writes the one table
    io::write_table(*out, outcome_table(c, rows, solver));
    if (opts->json) {
      std::cout << nlohmann::json{{"out", *out}, {"rows", rows.size()}}.dump() << '\n';
    } else {
      fmt::print("wrote {} rows to {}\n", rows.size(), *out);
    }
  });
}

void add_critical(CLI::App& app) {
  auto opts = std::make_shared<CaseOptions>();
  auto rel_tol = std::make_shared<double>(1e-11);
  CLI::App* cmd = app.add_subcommand("critical", "critical Stokes number St_c (GSL Brent)");
  opts->add_to(*cmd);
  cmd->add_option("--rel-tol", *rel_tol, "relative accuracy of St_c, 1e-15 to 1e-2 (default 1e-11)");
  cmd->callback([opts, rel_tol] {
    const SolverKind solver = parse_solver(opts->solver);
    const Case c = opts->load();
    check_critical_tolerance(*rel_tol);
    const CriticalResult r = find_critical(c, solver, *rel_tol);
    if (opts->json) {
      std::cout << nlohmann::json{{"St_c", r.St_c},
                                  {"v0_c", r.v0_c},
                                  {"solves", r.solves},
                                  {"iterations", r.iterations},
                                  {"bracket", {r.bracket_lo, r.bracket_hi}},
                                  {"rel_tol", r.rel_tol},
                                  {"solver", to_string(solver)},
                                  {"case", to_json(c)},
                                  {"build", io::build_metadata()}}
                       .dump(2)
                << '\n';
    } else {
      fmt::print("case {}: St_c = {:.12g} (v0 = {:.10g} m/s), {} solves, solver {}\n", c.name, r.St_c, r.v0_c, r.solves,
                 to_string(solver));
    }
  });
}

void add_presets(CLI::App& app) {
  auto json = std::make_shared<bool>(false);
  CLI::App* cmd = app.add_subcommand("presets", "list the built-in presets (seed Table I, III.B-C)");
  cmd->add_flag("--json", *json, "print JSON (default: a table)");
  cmd->callback([json] {
    if (*json) {
      nlohmann::json all = nlohmann::json::array();
      for (const Preset& p : presets()) {
        nlohmann::json j = to_json(p.value);
        j["material"] = p.material;
        all.push_back(j);
      }
      std::cout << all.dump(2) << '\n';
      return;
    }
    fmt::print("{:<28} {:>8} {:>6} {:>8} {:>6} {:>10} {:>6} {:>12}\n", "name", "rho", "E/GPa", "nu", "e_dry", "h0/µm",
               "mu", "roughness/µm");
    for (const Preset& p : presets()) {
      const Case& c = p.value;
      fmt::print("{:<28} {:>8.0f} {:>6.0f} {:>8.3f} {:>6.2f} {:>10.0f} {:>6.1f} {:>12.1f}\n", p.name, c.striker.density,
                 c.striker.youngs_modulus / 1e9, c.striker.poisson_ratio, c.restitution_dry,
                 c.liquid.film_thickness * 1e6, c.liquid.viscosity, c.model.roughness * 1e6);
    }
  });
}

void add_verify(CLI::App& app) {
  auto options = std::make_shared<VerifyOptions>();
  CLI::App* cmd = app.add_subcommand("verify", "DEM against the reference: errors, orders, largest dt");
  cmd->add_option("--preset", options->presets, "presets to study (repeatable; default: five of them, README)");
  cmd->add_option("--out", options->folder, "results folder (default: verify)");
  cmd->add_flag("--quick", options->quick, "dt down to 1e-8 s only (default: down to 1e-9 s)");
  cmd->callback([options] { run_verify(*options); });
}

void add_run(CLI::App& app) {
  auto out = std::make_shared<std::string>("results");
  auto points = std::make_shared<int>(200);
  CLI::App* cmd = app.add_subcommand("run", "the main job: e(St) and St_c for every preset and criterion");
  cmd->add_option("--out", *out, "results folder (default: results)");
  cmd->add_option("--points", *points, "points per e(St) table over St 0.5 to 20, 2 to 100000 (default 200)");
  cmd->callback([out, points] {
    if (*points < 2 || *points > 100000) {
      throw InputError(fmt::format("--points = {} is out of range; allowed: 2 <= points <= 100000", *points));
    }
    run_main_job(*out, *points);
  });
}

}  // namespace

void register_commands(CLI::App& app) {
  add_collide(app);
  add_table(app);
  add_critical(app);
  add_presets(app);
  add_run(app);
  add_verify(app);
  register_validation_commands(app);
  register_sph_command(app);
  register_sph_study_command(app);
  register_compare_command(app);
  register_export_command(app);
}

}  // namespace pendular::cli
