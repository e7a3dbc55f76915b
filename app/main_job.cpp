#include "app/main_job.hpp"

#include <chrono>
#include <filesystem>
#include <map>

#include <fmt/format.h>

#include "src/io/atomic_file.hpp"

#include "sweep/critical.hpp"
#include "sweep/sweep.hpp"
#include "app/plot.hpp"
#include "app/progress.hpp"
#include "app/validation_report.hpp"
#include "src/io/metadata.hpp"
#include "src/presets.hpp"

namespace pendular::cli {

void run_main_job(const std::string& folder, int points) {
  io::make_output_folder(folder);
  const auto start = std::chrono::steady_clock::now();
  const MinSeparation criteria[] = {MinSeparation::glass_transition, MinSeparation::constant};
  const auto St_values = parse_values(fmt::format("0.5:20:{}", points), false, "--St");

  std::vector<std::string> material_order;
  std::map<std::string, std::map<MinSeparation, Panel>> panels;
  std::vector<std::string> names, criterion_names;
  std::vector<double> St_c_values, e_at_20, gt_pressure, roughness;
  std::vector<double> solves;

  const std::size_t total = presets().size() * 2;
  std::size_t done = 0;
  ProgressReporter progress("main job", false);
  for (const Preset& p : presets()) {
    const std::string material(p.material);
    if (panels.find(material) == panels.end()) material_order.push_back(material);
    for (MinSeparation criterion : criteria) {
      Case c = p.value;
      c.model.min_separation = criterion;
      c.model.glass_transition_pressure = 9e6;
      const std::string stem = fmt::format("{}_{}", p.name, to_string(criterion));
      std::vector<double> speeds;
      for (double St : St_values) speeds.push_back(impact_speed(c, St));
      const auto rows = sweep(c, speeds, SolverKind::reference);
      const io::Table table = outcome_table(c, rows, SolverKind::reference);
      io::write_table((std::filesystem::path(folder) / (stem + ".h5")).string(), table);
      io::write_table((std::filesystem::path(folder) / (stem + ".csv")).string(), table);
      const CriticalResult r = find_critical(c, SolverKind::reference);
      names.emplace_back(p.name);
      criterion_names.emplace_back(to_string(criterion));
      St_c_values.push_back(r.St_c);
      solves.push_back(r.solves);
      e_at_20.push_back(rows.back().e);
      gt_pressure.push_back(c.model.glass_transition_pressure);
      roughness.push_back(c.model.roughness);
      Panel& panel = panels[material][criterion];
      panel.title = criterion == MinSeparation::constant ? "constant h_{min} = roughness"
                                                         : "glass transition, P_{gt} = 9 MPa";
      panel.curves.push_back({stem + ".csv", std::string(p.name)});
      progress(++done, total);
    }
  }

  io::Table summary;
  summary.columns = {
      {"preset", "-", "preset name", names},
      {"min_separation", "-", "minimum-separation criterion", criterion_names},
      {"St_c", "-", "critical Stokes number (reference solver, Brent to 1e-11 relative)", St_c_values},
      {"e_at_St_20", "-", "wet restitution at St = 20", e_at_20},
      {"glass_transition_pressure", "Pa", "P_gt", gt_pressure},
      {"roughness", "m", "Ra, the constant h_min", roughness},
      {"solves", "-", "collision solves used by the St_c search", solves},
  };
  summary.metadata = io::build_metadata();
  summary.metadata["job"] = "pendular run: every preset x {glass-transition, constant}";
  summary.metadata["St_range"] = fmt::format("0.5:20:{}", points);
  summary.metadata["solver"] = "reference";
  summary.metadata["rtol"] = SolverSettings{}.rtol;
  io::write_table((std::filesystem::path(folder) / "summary.csv").string(), summary);
  io::write_table((std::filesystem::path(folder) / "summary.h5").string(), summary);

  for (const std::string& material : material_order) {
    std::vector<Panel> row = {panels[material][MinSeparation::glass_transition],
                              panels[material][MinSeparation::constant]};
    plot_restitution(folder, "e_St_" + material, material + ": e(St), reference solver", row);
  }

  write_validation_report((std::filesystem::path(folder) / "validation").string());

  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  fmt::print("\n{:<28} {:>18} {:>14} {:>12}\n", "preset", "criterion", "St_c", "e(St=20)");
  for (std::size_t i = 0; i < names.size(); ++i) {
    fmt::print("{:<28} {:>18} {:>14.9f} {:>12.6f}\n", names[i], criterion_names[i], St_c_values[i], e_at_20[i]);
  }
  fmt::print("\nwrote {} tables ({} points each, .h5 + .csv), summary.csv/.h5 and e_St_<material>.png to {} "
             "in {:.1f} s\n", names.size(), points, folder, seconds);
}

}  // namespace pendular::cli
