#include "app/export_command.hpp"

#include <fstream>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "pendular/errors.hpp"
#include "src/case_io.hpp"
#include "src/io/atomic_file.hpp"
#include "sweep/request.hpp"
#include "validation/liggghts_export.hpp"

namespace pendular::cli {

void register_export_command(CLI::App& app) {
  struct Options {
    std::optional<std::string> file, preset;
    std::vector<std::string> sets;
    std::optional<double> St, v0, dt;
    std::string out;
    bool json = false;
  };
  auto o = std::make_shared<Options>();
  CLI::App* group = app.add_subcommand("export", "a case's collision as another program's input");
  group->require_subcommand(1);
  CLI::App* cmd = group->add_subcommand(
      "liggghts",
      "a LIGGGHTS 3.x input (Hertz, washino/capillary/viscous) that prints pendular-result e=... outcome=...");
  cmd->add_option("--case", o->file, "TOML case file (docs/case-file.md; default: the built-in default case)");
  cmd->add_option("--preset", o->preset, "built-in preset (see `pendular presets`)");
  cmd->add_option("--set", o->sets, "override a case key, table.key=value (repeatable; ranges in docs/case-file.md)");
  cmd->add_option("--St", o->St, "Stokes number (Eq. 2), > 0, its v0 in range as for --v0");
  cmd->add_option("--v0", o->v0, kImpactSpeedHelp);
  cmd->add_option(
      "--dt", o->dt,
      "LIGGGHTS' time step [s], 1e-12 to 1e-3 and at most a tenth of the Hertz contact time (default 1e-8)");
  cmd->add_option("--out", o->out, "the input file to write")->required();
  cmd->add_flag("--json", o->json, "print what was written as JSON (default: a line of text)");
  cmd->callback([o] {
    Case c =
        apply_dem_options(load_case({o->file, o->preset, o->sets}), DemOptions{o->dt, {}, {}, {}}, SolverKind::dem);
    if (const auto why = validation::liggghts_unsupported(c)) throw InputError("export liggghts: " + *why);
    const double v0 = impact_speed_from(c, o->St, o->v0);
    check_dem_step(c, SolverKind::dem, v0);
    io::check_output_file(o->out, "--out");
    const std::string input = validation::liggghts_input(c, v0);
    io::AtomicFile file(o->out, "--out");
    {
      std::ofstream f(file.temp());
      f << input;
      if (!f) throw InputError(fmt::format("--out {}: writing failed", o->out));
    }
    file.commit();
    if (o->json) {
      std::cout << nlohmann::json{{"out", o->out},
                                  {"v0", v0},
                                  {"St", stokes_number(c, v0)},
                                  {"dt", c.solver.dem.dt},
                                  {"compare_with", "pendular collide --solver dem --scheme plain (same case, --dt)"}}
                       .dump(2)
                << '\n';
    } else {
      fmt::print("wrote {}: run `liggghts -in {}`; it ends by printing pendular-result e=... outcome=...\n", o->out,
                 o->out);
    }
  });
}

}  // namespace pendular::cli
