#include "app/verify.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>

#include <fmt/format.h>

#include "src/io/atomic_file.hpp"

#include "sweep/critical.hpp"
#include "reference/reference_solver.hpp"
#include "app/progress.hpp"
#include "dem/dem.hpp"
#include "src/io/metadata.hpp"
#include "src/io/table.hpp"
#include "src/case_io.hpp"
#include "src/presets.hpp"

namespace pendular::cli {
namespace {

const char* default_presets[] = {"stainless-steel-smooth", "stainless-steel-32.5um", "chrome-steel-14um",
                                 "alumina-smooth", "alumina-44um"};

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

/// Least-squares slope of log(error) against log(dt), over the points with an error above
/// the reference's own accuracy.
double fitted_order(const std::vector<double>& dts, const std::vector<double>& errors) {
  double sx = 0, sy = 0, sxx = 0, sxy = 0, n = 0;
  for (std::size_t i = 0; i < dts.size(); ++i) {
    if (!(errors[i] > 1e-10)) continue;
    const double x = std::log(dts[i]), y = std::log(errors[i]);
    sx += x; sy += y; sxx += x * x; sxy += x * y; n += 1;
  }
  return n >= 2 ? (n * sxy - sx * sy) / (n * sxx - sx * sx) : std::nan("");
}

/// Largest dt of the grid such that the error stays within `bound` there and at every finer dt.
double largest_dt(const std::vector<double>& dts, const std::vector<double>& worst, double bound) {
  double best = std::nan("");
  for (std::size_t i = dts.size(); i-- > 0;) {  // from the finest up
    if (worst[i] > bound) break;
    best = dts[i];
  }
  return best;
}

}  // namespace

void run_verify(const VerifyOptions& options) {
  std::vector<std::string> names = options.presets;
  if (names.empty()) names.assign(std::begin(default_presets), std::end(default_presets));
  for (const std::string& n : names) preset(n);  // bad names fail before any work
  io::make_output_folder(options.folder);
  std::vector<double> dts = {1e-6, 3e-7, 1e-7, 3e-8, 1e-8, 3e-9, 1e-9};
  if (options.quick) dts.resize(5);
  const MinSeparation criteria[] = {MinSeparation::glass_transition, MinSeparation::constant};
  const DemScheme schemes[] = {DemScheme::plain, DemScheme::event_aware};

  // long table of every run
  std::vector<std::string> r_preset, r_criterion, r_scheme, r_event, r_outcome;
  std::vector<double> r_St, r_dt, r_e_ref, r_e_dem, r_err;
  // summary per preset x criterion x scheme
  std::vector<std::string> s_preset, s_criterion, s_scheme, s_event;
  std::vector<double> s_St_c, s_order, s_dt3, s_dt6, s_err_seed;
  // paper vs film-exit at dt = 1e-8, stride 1000
  std::vector<std::string> p_preset, p_criterion, p_out_paper, p_out_exit;
  std::vector<double> p_St, p_e_paper, p_e_exit, p_diff;
  // plot data: mean error per dt, one column per case and scheme
  std::map<std::string, std::vector<double>> curves;

  ProgressReporter progress("verify", false);
  const std::size_t total = names.size() * 2;
  std::size_t done = 0;
  for (const std::string& name : names) {
    for (MinSeparation criterion : criteria) {
      Case c = preset(name);
      c.model.min_separation = criterion;
      const double St_c = find_critical(c, SolverKind::reference).St_c;
      const std::vector<double> St_values = {1.05 * St_c, 1.5 * St_c, 3.0 * St_c, std::max(20.0, 4.0 * St_c)};
      std::vector<Outcome> refs;
      for (double St : St_values) refs.push_back(solve_reference(c, impact_speed(c, St)));
      for (DemScheme scheme : schemes) {
        std::vector<double> mean(dts.size(), 0.0), worst(dts.size(), 0.0);
        std::map<std::string, int> dominant_votes;
        for (std::size_t d = 0; d < dts.size(); ++d) {
          Case k = c;
          k.solver.dem = DemSettings{dts[d], 1000, DemReadout::film_exit, scheme, 0.2};
          for (std::size_t i = 0; i < St_values.size(); ++i) {
            const Outcome dem = solve_dem(k, refs[i].v0);
            const double err = std::abs(dem.e - refs[i].e);
            const std::string event = dominant_event(dem, refs[i]);
            if (dts[d] == 1e-8) ++dominant_votes[event];
            mean[d] += err / St_values.size();
            worst[d] = std::max(worst[d], err);
            r_preset.push_back(name);
            r_criterion.emplace_back(to_string(criterion));
            r_scheme.emplace_back(to_string(scheme));
            r_St.push_back(St_values[i]);
            r_dt.push_back(dts[d]);
            r_e_ref.push_back(refs[i].e);
            r_e_dem.push_back(dem.e);
            r_err.push_back(err);
            r_event.push_back(event);
            r_outcome.push_back(outcome_label(dem));
          }
        }
        const auto top = std::max_element(dominant_votes.begin(), dominant_votes.end(),
                                          [](const auto& a, const auto& b) { return a.second < b.second; });
        std::vector<double> fine_dts, fine_err;  // the order from dt <= 1e-7 (the asymptotic range)
        for (std::size_t d = 0; d < dts.size(); ++d) {
          if (dts[d] <= 1e-7) {
            fine_dts.push_back(dts[d]);
            fine_err.push_back(mean[d]);
          }
        }
        s_preset.push_back(name);
        s_criterion.emplace_back(to_string(criterion));
        s_scheme.emplace_back(to_string(scheme));
        s_St_c.push_back(St_c);
        s_order.push_back(fitted_order(fine_dts, fine_err));
        s_dt3.push_back(largest_dt(dts, worst, 1e-3));
        s_dt6.push_back(largest_dt(dts, worst, 1e-6));
        s_err_seed.push_back(worst[std::find(dts.begin(), dts.end(), 1e-8) - dts.begin()]);
        s_event.push_back(top == dominant_votes.end() ? "none" : top->first);
        curves[fmt::format("{}/{}/{}", name, to_string(criterion), to_string(scheme))] = mean;
      }
      // the read-outs differ where the spheres stick or leave the film late: look near St_c too
      const double readout_St[] = {0.9 * St_c, 0.99 * St_c, 1.0001 * St_c, 1.001 * St_c, 1.01 * St_c,
                                   1.05 * St_c, 1.5 * St_c, 3.0 * St_c};
      for (double St : readout_St) {
        Case k = c;
        k.solver.dem = DemSettings{1e-8, 1000, DemReadout::paper, DemScheme::plain, 0.2};
        const Outcome paper = solve_dem(k, impact_speed(c, St));
        k.solver.dem.readout = DemReadout::film_exit;
        const Outcome exit = solve_dem(k, impact_speed(c, St));
        p_preset.push_back(name);
        p_criterion.emplace_back(to_string(criterion));
        p_St.push_back(St);
        p_e_paper.push_back(paper.e);
        p_e_exit.push_back(exit.e);
        p_diff.push_back(paper.e - exit.e);
        p_out_paper.push_back(outcome_label(paper));
        p_out_exit.push_back(outcome_label(exit));
      }
      progress(++done, total);
    }
  }

  nlohmann::json meta = io::build_metadata();
  meta["job"] = "pendular verify: DEM (film-exit read-out) against the CVODE reference";
  meta["reference_rtol"] = SolverSettings{}.rtol;
  meta["St_spread"] = "1.05 St_c, 1.5 St_c, 3 St_c, max(20, 4 St_c)";
  const auto path = [&](const std::string& file) { return (std::filesystem::path(options.folder) / file).string(); };

  io::Table runs;
  runs.metadata = meta;
  runs.columns = {{"preset", "-", "preset", r_preset},
                  {"min_separation", "-", "criterion", r_criterion},
                  {"scheme", "-", "DEM scheme", r_scheme},
                  {"St", "-", "Stokes number", r_St},
                  {"dt", "s", "DEM time step", r_dt},
                  {"e_ref", "-", "reference e", r_e_ref},
                  {"e_dem", "-", "DEM e (film-exit read-out)", r_e_dem},
                  {"abs_error", "-", "|e_dem - e_ref|", r_err},
                  {"dominant_event", "-", "event after which the speed error grew most", r_event},
                  {"outcome", "-", "DEM outcome", r_outcome}};
  io::write_table(path("verify_runs.csv"), runs);
  io::write_table(path("verify_runs.h5"), runs);

  io::Table summary;
  summary.metadata = meta;
  summary.columns = {{"preset", "-", "preset", s_preset},
                     {"min_separation", "-", "criterion", s_criterion},
                     {"scheme", "-", "DEM scheme", s_scheme},
                     {"St_c", "-", "critical Stokes number", s_St_c},
                     {"order", "-", "observed order, fit of mean |de| over dt <= 1e-7 s", s_order},
                     {"dt_max_1e-3", "s", "largest dt of the grid with |de| <= 1e-3 there and below", s_dt3},
                     {"dt_max_1e-6", "s", "largest dt of the grid with |de| <= 1e-6 there and below", s_dt6},
                     {"max_error_at_1e-8", "-", "largest |de| at dt = 1e-8 s", s_err_seed},
                     {"dominant_event", "-", "most frequent dominant event at dt = 1e-8 s", s_event}};
  io::write_table(path("verify_summary.csv"), summary);

  io::Table readouts;
  readouts.metadata = meta;
  readouts.metadata["readout_comparison"] = "plain scheme, dt = 1e-8 s, stride 1000, t_end 0.2 s";
  readouts.columns = {{"preset", "-", "preset", p_preset},
                      {"min_separation", "-", "criterion", p_criterion},
                      {"St", "-", "Stokes number", p_St},
                      {"e_paper", "-", "e, paper read-out", p_e_paper},
                      {"e_film_exit", "-", "e, film-exit read-out", p_e_exit},
                      {"difference", "-", "e_paper - e_film_exit", p_diff},
                      {"outcome_paper", "-", "outcome, paper read-out", p_out_paper},
                      {"outcome_film_exit", "-", "outcome, film-exit read-out", p_out_exit}};
  io::write_table(path("verify_readouts.csv"), readouts);

  // plot: mean |de| against dt, log-log, one line per case and scheme
  io::Table plot;
  plot.metadata = meta;
  plot.columns.push_back({"dt", "s", "DEM time step", dts});
  for (const auto& [label, values] : curves) plot.columns.push_back({label, "-", "mean |de| over St", values});
  io::write_table(path("verify_convergence.csv"), plot);
  {
    std::ofstream gp(path("verify_convergence.gp"));
    gp << "# |e_DEM - e_ref| against dt; run: gnuplot verify_convergence.gp\n"
       << "set terminal pngcairo size 1100,700 font ',10'\nset output 'verify_convergence.png'\n"
       << "set datafile separator ','\nset datafile commentschars '#'\nset logscale xy\nset format xy '%.0e'\n"
       << "set xrange [1e-9:1e-6]\nset xlabel 'dt [s]'\nset ylabel 'mean |e_{DEM} - e_{ref}|'\nset key outside right font ',8'\nset grid\n"
       << "set title 'DEM convergence (film-exit read-out): plain (solid) and event-aware (dashed)'\n"
       << "titles = \"";
    for (std::size_t i = 1; i < plot.columns.size(); ++i) gp << (i > 1 ? " " : "") << plot.columns[i].name;
    // columns alternate event-aware, plain (alphabetical), starting at 2
    const std::size_t last = plot.columns.size();
    gp << "\"\nplot for [i=2:" << last << ":2] 'verify_convergence.csv' every ::1 using 1:i with linespoints "
       << "dashtype 2 title word(titles, i - 1), \\\n     for [i=3:" << last << ":2] 'verify_convergence.csv' every ::1 "
       << "using 1:i with linespoints dashtype 1 title word(titles, i - 1)\n";
  }
  if (std::system("command -v gnuplot >/dev/null 2>&1") == 0) {
    const std::string cmd = fmt::format("cd '{}' && gnuplot verify_convergence.gp 2>&1", options.folder);
    if (std::system(cmd.c_str()) != 0) fmt::print(stderr, "warning: gnuplot failed on verify_convergence.gp\n");
  } else {
    fmt::print(stderr, "warning: gnuplot not found; plot script left in {}\n", options.folder);
  }

  fmt::print("\n{:<24} {:>16} {:>12} {:>8} {:>6} {:>11} {:>11} {:>12} {:>14}\n", "preset", "criterion", "scheme", "St_c",
             "order", "dt(1e-3)", "dt(1e-6)", "|de|@1e-8", "dominant");
  for (std::size_t i = 0; i < s_preset.size(); ++i) {
    fmt::print("{:<24} {:>16} {:>12} {:>8.4f} {:>6.2f} {:>11.1e} {:>11.1e} {:>12.2e} {:>14}\n", s_preset[i],
               s_criterion[i], s_scheme[i], s_St_c[i], s_order[i], s_dt3[i], s_dt6[i], s_err_seed[i], s_event[i]);
  }
  double worst_readout = 0.0;
  for (double d : p_diff) worst_readout = std::max(worst_readout, std::abs(d));
  fmt::print("\npaper vs film-exit read-out (plain, dt 1e-8 s, stride 1000): largest |difference| {:.2e}\n",
             worst_readout);
  fmt::print("wrote verify_runs.csv/.h5, verify_summary.csv, verify_readouts.csv, verify_convergence.csv/.png to {}\n",
             options.folder);
}

}  // namespace pendular::cli
