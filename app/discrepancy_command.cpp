#include "app/discrepancy_command.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iostream>
#include <memory>

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <nlohmann/json.hpp>

#include "app/option_checks.hpp"
#include "pendular/errors.hpp"
#include "src/io/atomic_file.hpp"
#include "validation/discrepancy.hpp"
#include "validation/discrepancy_report.hpp"

namespace pendular::cli {

using validation::DataSet;
using validation::DiscrepancyResult;
using validation::DiscrepancySettings;

void add_discrepancy(CLI::App& app) {
  struct Options {
    std::string data, baseline = "glass-transition", effects = "all", report;
    std::optional<std::string> e_error;
    DiscrepancySettings settings;
    bool json = false, quiet = false, no_gp = false;
  };
  auto o = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand("discrepancy",
                                     "find where model and measurement disagree, name the missing "
                                     "effect, add it and show the gap shrink");
  cmd->add_option("--data", o->data, "measured-data CSV")->required();
  cmd->add_option("--baseline", o->baseline, "glass-transition | constant (default glass-transition)");
  cmd->add_option("--e-error", o->e_error,
                  "how e's error relates to v0's for every point: ratio (e = v_f/v0 from tracked speeds) | "
                  "independent (default: the file's e_error column, else ratio)");
  cmd->add_option("--effects", o->effects, "candidate ids, comma-separated, or all (default)");
  cmd->add_option("--report", o->report,
                  "folder for report.md, report.json and the e(St) plot (default: no report folder)");
  cmd->add_option("--viscosity-offset", o->settings.noise.viscosity_offset,
                  "prior sd of a series' ln viscosity offset, 0 to 1 exclusive (default 0.03)");
  cmd->add_option("--film-offset", o->settings.noise.film_offset,
                  "prior sd of a series' ln film offset, 0 to 1 exclusive (default 0.05)");
  cmd->add_option("--alpha", o->settings.alpha,
                  "family-wise false-alarm rate of the detection, 0 to 0.5 exclusive (default 0.05)");
  cmd->add_option("--margin", o->settings.margin, "chi2 lead the named effect needs over a rival, >= 0 (default 2)");
  cmd->add_option("--seed", o->settings.seed, "seed of the threshold's Monte Carlo draws, 0 to 2^64 - 1 (default 1)")
      ->check(seed_range());
  cmd->add_flag("--no-gp", o->no_gp, "skip the gap with a Gaussian-process correction (default: compute it)");
  cmd->add_flag("--json", o->json, "print the JSON report on stdout (default: a summary)");
  cmd->add_flag("--quiet", o->quiet, "no progress lines on stderr");
  cmd->callback([o] {
    DiscrepancySettings s = o->settings;
    s.baseline = validation::parse_baseline(o->baseline);
    s.candidates = validation::parse_candidates(o->effects);
    s.gp_correction = !o->no_gp;
    auto check = [](bool ok, const char* name, double v, const char* range) {
      if (!ok) throw InputError(fmt::format("{} = {} is out of range; allowed: {}", name, v, range));
    };
    check(s.noise.viscosity_offset > 0 && s.noise.viscosity_offset < 1, "--viscosity-offset", s.noise.viscosity_offset,
          "0 < x < 1");
    check(s.noise.film_offset > 0 && s.noise.film_offset < 1, "--film-offset", s.noise.film_offset, "0 < x < 1");
    check(s.alpha > 0 && s.alpha < 0.5, "--alpha", s.alpha, "0 < alpha < 0.5");
    check(s.margin >= 0 && std::isfinite(s.margin), "--margin", s.margin, "margin >= 0");
    if (!o->quiet) {
      // the steps: baseline, screen, a refit per candidate at most, the separating measurement,
      // two held-out refits, the Gaussian-process correction; the time left scales the mean step to the most that
      // remain
      const std::size_t most = 6 + s.candidates.size();
      auto step = std::make_shared<std::size_t>(0);
      const auto start = std::chrono::steady_clock::now();
      s.progress = [most, step, start](const std::string& line) {
        const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        const std::size_t k = ++*step;
        std::string when = fmt::format("step {} of at most {}, {:.0f} s so far", k, most, elapsed);
        if (k > 2 && elapsed > 2.0) {
          when += fmt::format(", ~{:.0f} s left at most",
                              elapsed / static_cast<double>(k - 1) * static_cast<double>(most - std::min(most, k - 1)));
        }
        fmt::print(stderr, "discrepancy: {} ({})\n", line, when);
      };
    }
    std::optional<io::OutputFolder> report;
    if (!o->report.empty()) report.emplace(o->report, "--report");
    std::vector<validation::Measurement> points = validation::read_measurements(o->data);
    if (o->e_error) {
      const validation::ErrorModel model = validation::parse_error_model(*o->e_error, "--e-error");
      for (validation::Measurement& m : points) m.e_error = model;
    }
    const DataSet data = validation::make_data_set(std::move(points));
    const DiscrepancyResult r = validation::analyse(data, s);
    const nlohmann::json j = validation::discrepancy_json(data, r, s, o->data);
    if (report) {
      validation::write_discrepancy_report(o->report, data, r, s, j);
      report->keep();
    }
    if (o->json) {
      std::cout << j.dump(2) << '\n';
    } else {
      fmt::print("decision: {}{}\n", to_string(r.decision),
                 r.effects.empty() ? std::string() : fmt::format(" ({})", fmt::join(r.effects, " + ")));
      for (const auto& line : r.reasons) fmt::print("  {}\n", line);
      fmt::print("gap before {:.3f}, after {}, with a smooth correction {} (1 = the noise)\n", r.gap_before,
                 r.gap_after ? fmt::format("{:.3f}", *r.gap_after) : "-",
                 r.gap_gp ? fmt::format("{:.3f}", *r.gap_gp) : "-");
    }
  });
}

}  // namespace pendular::cli
