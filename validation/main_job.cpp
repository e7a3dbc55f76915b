#include "validation/main_job.hpp"

#include <chrono>
#include <filesystem>
#include <map>

#include <fmt/format.h>

#include "src/io/atomic_file.hpp"
#include "src/io/metadata.hpp"
#include "src/io/restitution_plot.hpp"
#include "src/io/row_table.hpp"
#include "src/presets.hpp"
#include "sweep/critical.hpp"
#include "sweep/sweep.hpp"
#include "validation/validation_report.hpp"

namespace pendular::validation {
namespace {

const io::RowSchema<SummaryRow>& summary_schema() {
  static const io::RowSchema<SummaryRow> schema = {
      {"preset", "-", "preset name", &SummaryRow::preset},
      {"min_separation", "-", "minimum-separation criterion", &SummaryRow::criterion},
      {"St_c", "-", "critical Stokes number (reference solver, Brent to 1e-11 relative)", &SummaryRow::St_c},
      {"e_at_St_20", "-", "wet restitution at St = 20", &SummaryRow::e_at_20},
      {"glass_transition_pressure", "Pa", "P_gt", &SummaryRow::glass_transition_pressure},
      {"roughness", "m", "Ra, the constant h_min", &SummaryRow::roughness},
      {"solves", "-", "collision solves used by the St_c search", &SummaryRow::solves}};
  return schema;
}

/// The e(St) table of one preset and criterion (stem.h5 and stem.csv) and its St_c.
SummaryRow preset_under(const Preset& p, MinSeparation criterion, const std::vector<double>& St_values,
                        const std::filesystem::path& folder, const std::string& stem) {
  Case c = p.value;
  c.model.min_separation = criterion;
  c.model.glass_transition_pressure = 9e6;
  std::vector<double> speeds;
  for (double St : St_values) speeds.push_back(impact_speed(c, St));
  const auto rows = sweep(c, speeds, SolverKind::reference);
  const io::Table table = outcome_table(c, rows, SolverKind::reference);
  io::write_table((folder / (stem + ".h5")).string(), table);
  io::write_table((folder / (stem + ".csv")).string(), table);
  const CriticalResult r = find_critical(c, SolverKind::reference);
  return {
      std::string(p.name), std::string(to_string(criterion)), r.St_c, rows.back().e, c.model.glass_transition_pressure,
      c.model.roughness,   static_cast<double>(r.solves)};
}

void write_summary(const std::filesystem::path& folder, const std::vector<SummaryRow>& summary, int points) {
  nlohmann::json meta = io::build_metadata();
  meta["job"] = "pendular run: every preset x {glass-transition, constant}";
  meta["St_range"] = fmt::format("0.5:20:{}", points);
  meta["solver"] = "reference";
  meta["rtol"] = SolverSettings{}.rtol;
  const io::Table table = io::row_table(summary, summary_schema(), meta);
  io::write_table((folder / "summary.csv").string(), table);
  io::write_table((folder / "summary.h5").string(), table);
}

}  // namespace

MainJobResult run_main_job(const std::string& folder, int points, const std::string& measurements_csv,
                           const std::function<void(std::size_t, std::size_t)>& progress) {
  io::make_output_folder(folder);
  const auto start = std::chrono::steady_clock::now();
  const MinSeparation criteria[] = {MinSeparation::glass_transition, MinSeparation::constant};
  const auto St_values = parse_values(fmt::format("0.5:20:{}", points), false, "--St");

  std::vector<std::string> material_order;
  std::map<std::string, std::map<MinSeparation, io::PlotPanel>> panels;
  std::vector<SummaryRow> summary;
  const std::size_t total = presets().size() * 2;
  std::size_t done = 0;
  for (const Preset& p : presets()) {
    const std::string material(p.material);
    if (panels.find(material) == panels.end()) material_order.push_back(material);
    for (MinSeparation criterion : criteria) {
      const std::string stem = fmt::format("{}_{}", p.name, to_string(criterion));
      summary.push_back(preset_under(p, criterion, St_values, folder, stem));
      io::PlotPanel& panel = panels[material][criterion];
      panel.title =
          criterion == MinSeparation::constant ? "constant h_{min} = roughness" : "glass transition, P_{gt} = 9 MPa";
      panel.curves.push_back({stem + ".csv", std::string(p.name)});
      if (progress) progress(++done, total);
    }
  }
  write_summary(folder, summary, points);
  for (const std::string& material : material_order) {
    const std::vector<io::PlotPanel> row = {panels[material][MinSeparation::glass_transition],
                                            panels[material][MinSeparation::constant]};
    io::plot_restitution(folder, "e_St_" + material, material + ": e(St), reference solver", row);
  }
  write_validation_report((std::filesystem::path(folder) / "validation").string(), measurements_csv);

  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return {summary, seconds};
}

}  // namespace pendular::validation
