#include "app/compare_command.hpp"

#include <cmath>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "pendular/errors.hpp"
#include "src/case_io.hpp"
#include "src/io/atomic_file.hpp"
#include "validation/integrator_comparison.hpp"

namespace pendular::cli {

void register_compare_command(CLI::App& app) {
  struct Options {
    std::optional<std::string> file, preset, plot;
    std::vector<std::string> sets;
    std::string data;
    bool json = false;
  };
  auto o = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand(
      "compare", "another integrator's e against the reference: errors per row, observed orders in dt, a plot");
  cmd->add_option(
      "--case", o->file,
      "TOML case file the results were computed for (docs/case-file.md; default: the built-in default case)");
  cmd->add_option("--preset", o->preset, "built-in preset, instead of --case (see `pendular presets`)");
  cmd->add_option("--set", o->sets, "override a case key, table.key=value (repeatable; ranges in docs/case-file.md)");
  cmd->add_option("--data", o->data, "results CSV: St or v0, e, optional dt and label (docs/commands.md)")->required();
  cmd->add_option("--plot", o->plot,
                  "folder for compare.csv and compare_error.png, |error| against dt (default: no plot)");
  cmd->add_flag("--json", o->json, "print one JSON object on stdout (default: a table)");
  cmd->callback([o] {
    const Case c = load_case({o->file, o->preset, o->sets});
    std::optional<io::OutputFolder> plot;
    if (o->plot) plot.emplace(*o->plot, "--plot");
    const validation::Comparison r = validation::compare_with_reference(c, validation::read_results(o->data, c));
    const nlohmann::json j = validation::comparison_json(c, r, o->data);
    if (plot) {
      validation::write_comparison_plot(plot->path(), r, j);
      plot->keep();
    }
    if (o->json) {
      std::cout << j.dump(2) << '\n';
      return;
    }
    fmt::print("{:>6} {:>12} {:>12} {:>10} {:>20} {:>20} {:>11}\n", "line", "St", "v0 [m/s]", "dt [s]", "e",
               "e_reference", "error");
    for (const validation::ResultRow& row : r.rows) {
      fmt::print("{:>6} {:>12.6g} {:>12.6g} {:>10} {:>20.15f} {:>20.15f} {:>11.3e}{}\n", row.line,
                 row.St ? *row.St : stokes_number(c, row.v0), row.v0, row.dt ? fmt::format("{:.3g}", *row.dt) : "-",
                 row.e, row.e_reference, row.error, row.label.empty() ? "" : "  " + row.label);
    }
    fmt::print("largest |error| {:.3e} (line {})\n", r.max_abs_error, r.max_line);
    for (const validation::OrderFit& f : r.orders) {
      if (std::isnan(f.order)) {
        fmt::print("no order at {}{}: fewer than two of its {} errors reach {:g}, what the reference resolves\n",
                   f.St ? fmt::format("St = {:g}", *f.St) : fmt::format("v0 = {:g} m/s", f.v0),
                   f.label.empty() ? "" : " (" + f.label + ")", f.dts.size(), validation::kResolvableError);
        continue;
      }
      fmt::print("observed order {:.4f}{} at {}{} ({} of {} time steps fitted)\n", f.order,
                 std::isnan(f.order_se) ? "" : fmt::format(" +- {:.2g}", f.order_se),
                 f.St ? fmt::format("St = {:g}", *f.St) : fmt::format("v0 = {:g} m/s", f.v0),
                 f.label.empty() ? "" : " (" + f.label + ")", f.points_fitted, f.dts.size());
    }
  });
}

}  // namespace pendular::cli
