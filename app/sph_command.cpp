#include "app/sph_command.hpp"

#include <cmath>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include "app/progress.hpp"
#include "sph/collision_plan.hpp"
#include "sph/collision_run.hpp"
#include "src/case_io.hpp"
#include "src/errors.hpp"

namespace pendular::cli {
namespace {

struct SphOptions {
  std::string file;
  std::vector<std::string> sets;
  std::optional<double> v0, St;
  std::string out = "sph-results";
  bool quiet = false, json = false;
};

/// The plan from the case file, its [sph] table, the --set overrides and the impact speed.
sph::SphRun plan_from(const SphOptions& o) {
  std::vector<std::string> case_sets;
  const sph::SphSettings settings = sph::read_sph_settings(o.file, o.sets, case_sets);
  const Case c = load_case({o.file, std::nullopt, case_sets});
  if (o.St.has_value() == o.v0.has_value()) throw InputError("give exactly one of --St and --v0");
  const double x = o.St ? *o.St : *o.v0;
  if (!(std::isfinite(x) && x > 0.0)) {
    throw InputError(fmt::format("{} = {} is out of range; allowed: finite values > 0", o.St ? "--St" : "--v0", x));
  }
  return sph::plan(c, o.St ? impact_speed(c, *o.St) : *o.v0, settings);
}

void print_run(const sph::CollisionRunResult& r, const std::string& folder, bool json) {
  if (json) {
    fmt::print("{}\n", r.summary.dump());
    return;
  }
  const sph::BodyRow& last = r.rows.back();
  fmt::print("sph: {} steps, {} particles ({} fluid), stopped by {} at t = {:.6g} s\n", r.steps, r.particles,
             r.fluid_particles, r.stopped_by, last.t);
  fmt::print("gap {:.6g} m, approach speed {:.6g} m/s (reference {:.6g}), force {:.6g} N (truncated law {:.6g})\n",
             last.gap, last.approach_speed, last.approach_speed_reference, last.force_sph, last.force_truncated_law);
  fmt::print("results in {}/ (body.csv, body.h5, summary.json, particles.pvd, sph.png)\n", folder);
}

}  // namespace

void register_sph_command(CLI::App& app) {
  auto o = std::make_shared<SphOptions>();
  CLI::App* cmd = app.add_subcommand("sph",
                                     "SPH of the squeezed film (r-z) for a case's [sph] table; "
                                     "results, ParaView files and the reference cross-check in a folder");
  cmd->add_option("case", o->file, "TOML case file with an optional [sph] table")->required();
  cmd->add_option("--v0", o->v0, "impact speed [m/s]");
  cmd->add_option("--St", o->St, "Stokes number (instead of --v0)");
  cmd->add_option("--set", o->sets, "override a key, table.key=value (sph.* too; repeatable)");
  cmd->add_option("--out", o->out, "output folder (default sph-results)");
  cmd->add_flag("--quiet", o->quiet, "no progress line");
  cmd->add_flag("--json", o->json, "print the summary as one JSON object on stdout");
  cmd->callback([o] {
    const sph::SphRun run = plan_from(*o);
    ProgressReporter progress("sph", o->quiet);
    print_run(sph::run_collision(run, o->out, std::ref(progress)), o->out, o->json);
  });
}

}  // namespace pendular::cli
