#include "validation/dem_convergence.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <optional>

#include <fmt/format.h>

#include "dem/dem.hpp"
#include "reference/reference_solver.hpp"
#include "src/case_io.hpp"
#include "pendular/errors.hpp"
#include "src/io/atomic_file.hpp"
#include "src/io/gnuplot.hpp"
#include "src/io/metadata.hpp"
#include "src/presets.hpp"
#include "sweep/critical.hpp"

namespace pendular::validation {
namespace {

const char* const default_presets[] = {"stainless-steel-smooth", "stainless-steel-32.5um", "chrome-steel-14um",
                                       "alumina-smooth", "alumina-44um"};
constexpr MinSeparation criteria[] = {MinSeparation::glass_transition, MinSeparation::constant};
constexpr DemScheme schemes[] = {DemScheme::plain, DemScheme::event_aware};
/// The seed's time step: where the dominant event is counted and the error reported.
constexpr double seed_dt = 1e-8;

std::vector<double> time_step_grid(bool quick) {
  std::vector<double> dts = {1e-6, 3e-7, 1e-7, 3e-8, 1e-8, 3e-9, 1e-9};
  if (quick) dts.resize(5);
  return dts;
}

/// The event after which the DEM's error in the relative speed grew most (events matched by
/// kind with the reference's; max-overlap skipped).
std::string dominant_event(const Outcome& dem, const Outcome& ref) {
  auto speed_at = [](const Outcome& o, EventKind k) -> std::optional<double> {
    for (const EventRecord& e : o.events) {
      if (e.kind == k) return e.v;
    }
    return std::nullopt;
  };
  double previous = 0.0, largest = -1.0;
  std::string name = "none";
  for (const EventRecord& e : ref.events) {
    if (e.kind == EventKind::max_overlap) continue;
    const auto v = speed_at(dem, e.kind);
    if (!v) continue;
    const double err = std::abs(*v - e.v) / ref.v0;
    if (err - previous > largest) {
      largest = err - previous;
      name = std::string(to_string(e.kind));
    }
    previous = err;
  }
  return name;
}

/// One preset under one criterion: its St_c, the spread of St and the reference there.
struct StudyCase {
  std::string preset;
  Case c;
  double St_c = 0.0;
  std::vector<double> St_values;
  std::vector<Outcome> refs;
};

StudyCase study_case(const std::string& name, MinSeparation criterion) {
  StudyCase s{name, preset(name), 0.0, {}, {}};
  s.c.model.min_separation = criterion;
  s.St_c = find_critical(s.c, SolverKind::reference).St_c;
  s.St_values = {1.05 * s.St_c, 1.5 * s.St_c, 3.0 * s.St_c, std::max(20.0, 4.0 * s.St_c)};
  for (double St : s.St_values) s.refs.push_back(solve_reference(s.c, impact_speed(s.c, St)));
  return s;
}

/// The DEM of one scheme over the dt grid at every St of the case: one row per run, and per dt
/// the mean and largest error over St.
struct SchemeRuns {
  std::vector<DemRunRow> rows;
  std::vector<double> mean, worst;
};

SchemeRuns scheme_runs(const StudyCase& s, DemScheme scheme, const std::vector<double>& dts) {
  SchemeRuns out{{}, std::vector<double>(dts.size(), 0.0), std::vector<double>(dts.size(), 0.0)};
  for (std::size_t d = 0; d < dts.size(); ++d) {
    Case k = s.c;
    k.solver.dem = DemSettings{dts[d], 1000, DemReadout::film_exit, scheme, 0.2};
    for (std::size_t i = 0; i < s.St_values.size(); ++i) {
      const Outcome dem = solve_dem(k, s.refs[i].v0);
      const double err = std::abs(dem.e - s.refs[i].e);
      out.mean[d] += err / static_cast<double>(s.St_values.size());
      out.worst[d] = std::max(out.worst[d], err);
      out.rows.push_back({s.preset, std::string(to_string(s.c.model.min_separation)), std::string(to_string(scheme)),
                          s.St_values[i], dts[d], s.refs[i].e, dem.e, err, dominant_event(dem, s.refs[i]),
                          outcome_label(dem)});
    }
  }
  return out;
}

/// The summary of one scheme's runs: order from dt <= 1e-7 s (the asymptotic range), largest dt
/// per bound, the error at the seed's dt and the most frequent dominant event there.
DemSummaryRow summarise_scheme(const StudyCase& s, DemScheme scheme, const std::vector<double>& dts,
                               const SchemeRuns& runs) {
  std::map<std::string, int> votes;
  for (const DemRunRow& row : runs.rows) {
    if (row.dt == seed_dt) ++votes[row.dominant_event];
  }
  const auto top =
      std::max_element(votes.begin(), votes.end(), [](const auto& a, const auto& b) { return a.second < b.second; });
  std::vector<double> fine_dts, fine_err;
  for (std::size_t d = 0; d < dts.size(); ++d) {
    if (dts[d] <= 1e-7) {
      fine_dts.push_back(dts[d]);
      fine_err.push_back(runs.mean[d]);
    }
  }
  const auto at_seed = static_cast<std::size_t>(std::find(dts.begin(), dts.end(), seed_dt) - dts.begin());
  return {s.preset,
          std::string(to_string(s.c.model.min_separation)),
          std::string(to_string(scheme)),
          s.St_c,
          fitted_order(fine_dts, fine_err),
          largest_dt(dts, runs.worst, 1e-3),
          largest_dt(dts, runs.worst, 1e-6),
          runs.worst[at_seed],
          top == votes.end() ? "none" : top->first};
}

/// The paper read-out against film-exit: they differ where the spheres stick or leave the film
/// late, so near St_c too.
std::vector<ReadoutRow> readout_rows(const StudyCase& s) {
  const double St_c = s.St_c;
  const double readout_St[] = {0.9 * St_c,  0.99 * St_c, 1.0001 * St_c, 1.001 * St_c,
                               1.01 * St_c, 1.05 * St_c, 1.5 * St_c,    3.0 * St_c};
  std::vector<ReadoutRow> rows;
  for (double St : readout_St) {
    Case k = s.c;
    k.solver.dem = DemSettings{seed_dt, 1000, DemReadout::paper, DemScheme::plain, 0.2};
    const Outcome paper = solve_dem(k, impact_speed(s.c, St));
    k.solver.dem.readout = DemReadout::film_exit;
    const Outcome exit = solve_dem(k, impact_speed(s.c, St));
    rows.push_back({s.preset, std::string(to_string(s.c.model.min_separation)), St, paper.e, exit.e, paper.e - exit.e,
                    outcome_label(paper), outcome_label(exit)});
  }
  return rows;
}

nlohmann::json study_metadata() {
  nlohmann::json meta = io::build_metadata();
  meta["job"] = "pendular verify: DEM (film-exit read-out) against the CVODE reference";
  meta["reference_rtol"] = SolverSettings{}.rtol;
  meta["St_spread"] = "1.05 St_c, 1.5 St_c, 3 St_c, max(20, 4 St_c)";
  return meta;
}

/// Mean |de| against dt, log-log, one line per case and scheme: the table and its script.
void write_convergence_plot(const std::filesystem::path& folder, const DemConvergenceResult& r,
                            const nlohmann::json& meta) {
  io::Table plot;
  plot.metadata = meta;
  plot.columns.push_back({"dt", "s", "DEM time step", r.dts});
  for (const auto& [label, values] : r.curves) plot.columns.push_back({label, "-", "mean |de| over St", values});
  io::write_table((folder / "verify_convergence.csv").string(), plot);
  // one panel per scheme; in each, one colour per preset and a line style per criterion (the
  // labels are "preset/criterion/scheme")
  std::vector<std::string> presets_seen;
  struct Curve {
    std::size_t column;
    std::string preset, criterion, scheme;
  };
  std::vector<Curve> curves;
  for (std::size_t i = 1; i < plot.columns.size(); ++i) {
    const std::string& label = plot.columns[i].name;
    const auto a = label.find('/'), b = label.rfind('/');
    Curve c{i + 1, label.substr(0, a), label.substr(a + 1, b - a - 1), label.substr(b + 1)};
    if (std::find(presets_seen.begin(), presets_seen.end(), c.preset) == presets_seen.end()) {
      presets_seen.push_back(c.preset);
    }
    curves.push_back(c);
  }
  {
    std::ofstream gp(folder / "verify_convergence.gp");
    gp << "# |e_DEM - e_ref| against dt, one panel per DEM scheme; run: gnuplot verify_convergence.gp\n"
       << "set terminal pngcairo size 1400,620 font ',10'\nset encoding utf8\nset output 'verify_convergence.png'\n"
       << "set datafile separator ','\nset datafile commentschars '#'\nset logscale xy\nset format xy '10^{%T}'\n"
       << "set xrange [1e-9:1e-6]\nset xlabel 'time step dt [s]'\nset ylabel 'mean |e_{DEM} - e_{ref}| over St'\n"
       << "set key top left font ',8'\nset grid\nset multiplot layout 1,2 title "
       << io::gnuplot_quoted(
              "DEM convergence (film-exit read-out): colour = preset, solid = glass transition, "
              "dashed = constant minimum separation")
       << "\n";
    for (const char* scheme : {"plain", "event-aware"}) {
      gp << "set title " << io::gnuplot_quoted(std::string("scheme: ") + scheme) << "\nplot ";
      bool first = true;
      for (const Curve& c : curves) {
        if (c.scheme != scheme) continue;
        const auto colour = std::find(presets_seen.begin(), presets_seen.end(), c.preset) - presets_seen.begin() + 1;
        const bool constant = c.criterion == "constant";
        gp << (first ? "" : ", \\\n     ")
           << fmt::format("'verify_convergence.csv' every ::1 using 1:{} with linespoints lc {} dt {} pt {} title ",
                          c.column, colour, constant ? 2 : 1, constant ? 9 : 7)
           << io::gnuplot_quoted(c.preset + ", " + c.criterion) << " noenhanced";
        first = false;
      }
      gp << "\n";
    }
    gp << "unset multiplot\n";
  }
  io::run_gnuplot(folder, "verify_convergence.gp");
}

}  // namespace

const io::RowSchema<DemRunRow>& dem_run_schema() {
  static const io::RowSchema<DemRunRow> schema = {
      {"preset", "-", "preset", &DemRunRow::preset},
      {"min_separation", "-", "criterion", &DemRunRow::criterion},
      {"scheme", "-", "DEM scheme", &DemRunRow::scheme},
      {"St", "-", "Stokes number", &DemRunRow::St},
      {"dt", "s", "DEM time step", &DemRunRow::dt},
      {"e_ref", "-", "reference e", &DemRunRow::e_ref},
      {"e_dem", "-", "DEM e (film-exit read-out)", &DemRunRow::e_dem},
      {"abs_error", "-", "|e_dem - e_ref|", &DemRunRow::abs_error},
      {"dominant_event", "-", "event after which the speed error grew most", &DemRunRow::dominant_event},
      {"outcome", "-", "DEM outcome", &DemRunRow::outcome}};
  return schema;
}

const io::RowSchema<DemSummaryRow>& dem_summary_schema() {
  static const io::RowSchema<DemSummaryRow> schema = {
      {"preset", "-", "preset", &DemSummaryRow::preset},
      {"min_separation", "-", "criterion", &DemSummaryRow::criterion},
      {"scheme", "-", "DEM scheme", &DemSummaryRow::scheme},
      {"St_c", "-", "critical Stokes number", &DemSummaryRow::St_c},
      {"order", "-", "observed order, fit of mean |de| over dt <= 1e-7 s", &DemSummaryRow::order},
      {"dt_max_1e-3", "s", "largest dt of the grid with |de| <= 1e-3 there and below", &DemSummaryRow::dt_max_1e3},
      {"dt_max_1e-6", "s", "largest dt of the grid with |de| <= 1e-6 there and below", &DemSummaryRow::dt_max_1e6},
      {"max_error_at_1e-8", "-", "largest |de| at dt = 1e-8 s", &DemSummaryRow::max_error_at_1e8},
      {"dominant_event", "-", "most frequent dominant event at dt = 1e-8 s", &DemSummaryRow::dominant_event}};
  return schema;
}

const io::RowSchema<ReadoutRow>& readout_schema() {
  static const io::RowSchema<ReadoutRow> schema = {
      {"preset", "-", "preset", &ReadoutRow::preset},
      {"min_separation", "-", "criterion", &ReadoutRow::criterion},
      {"St", "-", "Stokes number", &ReadoutRow::St},
      {"e_paper", "-", "e, paper read-out", &ReadoutRow::e_paper},
      {"e_film_exit", "-", "e, film-exit read-out", &ReadoutRow::e_film_exit},
      {"difference", "-", "e_paper - e_film_exit", &ReadoutRow::difference},
      {"outcome_paper", "-", "outcome, paper read-out", &ReadoutRow::outcome_paper},
      {"outcome_film_exit", "-", "outcome, film-exit read-out", &ReadoutRow::outcome_film_exit}};
  return schema;
}

double DemConvergenceResult::largest_readout_difference() const {
  double worst = 0.0;
  for (const ReadoutRow& row : readouts) worst = std::max(worst, std::abs(row.difference));
  return worst;
}

double fitted_order(const std::vector<double>& dts, const std::vector<double>& errors) {
  double sx = 0, sy = 0, sxx = 0, sxy = 0, n = 0;
  for (std::size_t i = 0; i < dts.size(); ++i) {
    if (!(errors[i] > 1e-10)) continue;
    const double x = std::log(dts[i]), y = std::log(errors[i]);
    sx += x;
    sy += y;
    sxx += x * x;
    sxy += x * y;
    n += 1;
  }
  return n >= 2 ? (n * sxy - sx * sy) / (n * sxx - sx * sx) : std::nan("");
}

double largest_dt(const std::vector<double>& dts, const std::vector<double>& worst, double bound) {
  double best = std::nan("");
  for (std::size_t i = dts.size(); i-- > 0;) {  // from the finest up
    if (worst[i] > bound) break;
    best = dts[i];
  }
  return best;
}

std::vector<std::string> study_presets(const DemConvergenceSettings& settings) {
  std::vector<std::string> names = settings.presets;
  if (names.empty()) names.assign(std::begin(default_presets), std::end(default_presets));
  for (const std::string& n : names) preset(n);  // throws InputError for an unknown name
  return names;
}

DemConvergenceResult run_dem_convergence(const DemConvergenceSettings& settings, const StudyProgress& progress) {
  const std::vector<std::string> names = study_presets(settings);
  DemConvergenceResult result;
  result.dts = time_step_grid(settings.quick);
  const std::size_t total = names.size() * std::size(criteria);
  std::size_t done = 0;
  for (const std::string& name : names) {
    for (MinSeparation criterion : criteria) {
      const StudyCase s = study_case(name, criterion);
      for (DemScheme scheme : schemes) {
        SchemeRuns runs = scheme_runs(s, scheme, result.dts);
        result.summary.push_back(summarise_scheme(s, scheme, result.dts, runs));
        result.curves[fmt::format("{}/{}/{}", name, to_string(criterion), to_string(scheme))] = runs.mean;
        result.runs.insert(result.runs.end(), std::make_move_iterator(runs.rows.begin()),
                           std::make_move_iterator(runs.rows.end()));
      }
      const std::vector<ReadoutRow> readouts = readout_rows(s);
      result.readouts.insert(result.readouts.end(), readouts.begin(), readouts.end());
      if (progress) progress(++done, total);
    }
  }
  return result;
}

void write_dem_convergence(const std::filesystem::path& folder, const DemConvergenceResult& result) {
  io::make_output_folder(folder);
  const nlohmann::json meta = study_metadata();
  const io::Table runs = io::row_table(result.runs, dem_run_schema(), meta);
  io::write_table((folder / "verify_runs.csv").string(), runs);
  io::write_table((folder / "verify_runs.h5").string(), runs);
  io::write_table((folder / "verify_summary.csv").string(), io::row_table(result.summary, dem_summary_schema(), meta));
  nlohmann::json readout_meta = meta;
  readout_meta["readout_comparison"] = "plain scheme, dt = 1e-8 s, stride 1000, t_end 0.2 s";
  io::write_table((folder / "verify_readouts.csv").string(),
                  io::row_table(result.readouts, readout_schema(), readout_meta));
  write_convergence_plot(folder, result, meta);
}

}  // namespace pendular::validation
