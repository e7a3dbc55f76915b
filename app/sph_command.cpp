#include "app/sph_command.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <fmt/ranges.h>

#include "sweep/request.hpp"
#include "app/progress.hpp"
#include "app/ranks.hpp"
#include "sph/collision_plan.hpp"
#include "sph/collision_run.hpp"
#include "sph/study.hpp"
#include "src/case_io.hpp"
#include "pendular/errors.hpp"
#include "src/io/atomic_file.hpp"

namespace pendular::cli {
namespace {

struct SphOptions {
  std::string file;
  std::vector<std::string> sets;
  std::optional<double> v0, St;
  std::string out = "sph-results";
  bool quiet = false, json = false;
  // sph-study
  std::vector<double> spacings, c0_factors, density_scales;
  std::optional<std::string> geometry;
  std::optional<std::string> reanalyse;
};

struct Planned {
  Case c;
  double v0;
  sph::SphSettings settings;
};

/// The case, its [sph] settings with the --set overrides, and the impact speed.
Planned read_inputs(const SphOptions& o) {
  std::vector<std::string> case_sets;
  sph::SphSettings settings = sph::read_sph_settings(o.file, o.sets, case_sets);
  if (o.geometry) settings.geometry = sph::parse_geometry(*o.geometry);
  const Case c = load_case({o.file, std::nullopt, case_sets});
  return {c, impact_speed_from(c, o.St, o.v0), settings};
}

/// The plan from the case file, its [sph] table, the --set overrides and the impact speed.
sph::SphRun plan_from(const SphOptions& o) {
  const Planned p = read_inputs(o);
  return sph::plan(p.c, p.v0, p.settings);
}

/// Per C0 and film stiffness of the study, once: the compressible Reynolds film of that fluid (its dx -> 0 limit).
void print_film_limits(const sph::StudyResult& r) {
  for (const sph::FilmLimit& l :
       sph::film_limits(r.rows, r.summary.value("reference_by_run", nlohmann::json::object()))) {
    const nlohmann::json& f = l.film;
    if (f.contains("error")) {
      fmt::print("C0 = {} v0, k = {}: compressible film: {}\n", l.c0_factor, l.density_scale_list(),
                 f["error"].get<std::string>());
      continue;
    }
    const std::string e = f["e"].is_number() ? fmt::format(", e = {:.4f}", f["e"].get<double>()) : "";
    fmt::print(
        "C0 = {} v0, k = {}: compressible film (dx -> 0): {}{}, closest gap {:.3g} um, peak {:.3g} MPa "
        "(rho {:.3f} rho0), recoil up to {:.3g} v0\n",
        l.c0_factor, l.density_scale_list(), f["outcome"].get<std::string>(), e, 1e6 * f["closest_gap"].get<double>(),
        1e-6 * f["peak_pressure"].get<double>(), f["peak_density_ratio"].get<double>(),
        f["peak_recoil_speed"].get<double>() / r.summary.value("v0", 1.0));
  }
}

void print_study(const sph::StudyResult& r, const std::string& folder, bool json) {
  if (json) {
    fmt::print("{}\n", r.summary.dump());
    return;
  }
  fmt::print("{:>12} {:>8} {:>6} {:>8} {:>13} {:>12} {:>10} {:>8}\n", "spacing[µm]", "C0/v0", "k", "e", "outcome",
             "p_peak[MPa]", "particles", "wall[s]");
  for (const sph::StudyRow& row : r.rows) {
    fmt::print("{:>12.4g} {:>8.4g} {:>6.3g} {:>8.4f} {:>13} {:>12.4g} {:>10.0f} {:>8.1f}\n", 1e6 * row.spacing,
               row.c0_factor, row.density_scale, row.e, row.outcome, 1e-6 * row.peak_pressure, row.particles,
               row.wall_s);
  }
  for (const sph::Extrapolation& x : r.extrapolations) {
    fmt::print("C0 = {} v0, k = {}: e extrapolated to dx -> 0: {:.4f} +- {:.4f} (from {}, {} fits)", x.c0_factor,
               x.density_scale, x.e0, x.sigma, x.headline, x.fits.size());
    if (std::isfinite(x.spacing_at_zero)) fmt::print("; e vanishes below dx = {:.3g} um", 1e6 * x.spacing_at_zero);
    fmt::print("\n");
  }
  for (const sph::DensityScaleFit& f : r.density_scale_fits) {
    const std::string sigma = fmt::format(" +- {:.4f}{}", f.sigma, f.e.size() < 3 ? " (two k: linearity assumed)" : "");
    fmt::print("dx = {:.4g} um, C0 = {} v0: e at k = 1 (linear in k over k = {}): {:.4f}{}; de/dk = {:+.2e}",
               1e6 * f.spacing, f.c0_factor, fmt::join(f.density_scales, ", "), f.e_at_real_density, sigma, f.slope);
    for (std::size_t i = 0; i < f.density_scales.size(); ++i) {
      fmt::print("{} k = {:g} {:+.4f}", i ? "," : ";", f.density_scales[i], f.e[i] - f.e_at_real_density);
    }
    if (f.reynolds_number > 1.0) {
      fmt::print("; the film's Reynolds number at k = {:g} is {:.3g}, not << 1: e need not be linear in k",
                 f.density_scales.back(), f.reynolds_number);
    }
    fmt::print("\n");
  }
  print_film_limits(r);
  fmt::print("results in {}/ (study.csv, study.h5, study.json, sph_e.png, sph_pressure.png, sph_fields.png, runs/)\n",
             folder);
}

void print_run(const sph::CollisionRunResult& r, const std::string& folder, bool json) {
  if (json) {
    fmt::print("{}\n", r.summary.dump());
    return;
  }
  const sph::BodyRow& last = r.rows.back();
  fmt::print("sph: {} steps, {} particles ({} fluid), stopped by {} at t = {:.6g} s\n", r.steps, r.particles,
             r.fluid_particles, r.stopped_by, last.t);
  if (r.collision) {
    const sph::CollisionReadout& c = *r.collision;
    const std::string e = c.separating_at_end
                              ? "none: the spheres still parted at sph.end_time; raise it or leave it out"
                              : fmt::format("{:.4f}", c.e);
    fmt::print("e = {} ({}), peak film pressure {:.4g} MPa at a gap of {:.4g} um, closest gap {:.4g} um\n", e,
               sph::collision_outcome(c), 1e-6 * c.peak_pressure, 1e6 * c.peak_pressure_gap, 1e6 * c.closest_gap);
    if (r.summary.contains("reference")) {
      // a reference without an e (the compressible film reaching contact, a failed reference) says why
      for (const auto& [name, ref] : r.summary["reference"].items()) {
        if (ref.contains("e") && ref["e"].is_number()) {
          fmt::print("  reference, {}: e = {:.4f} ({})\n", name, ref["e"].get<double>(),
                     ref.value("outcome", std::string("?")));
        } else if (ref.contains("outcome")) {
          fmt::print("  reference, {}: {}, no e\n", name, ref["outcome"].get<std::string>());
        } else if (ref.contains("error")) {
          fmt::print("  reference, {}: failed: {}\n", name, ref["error"].get<std::string>());
        }
      }
    }
    fmt::print("results in {}/ (body.csv, body.h5, summary.json, particles.pvd, sph.png)\n", folder);
    return;
  }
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
  cmd->add_option("--v0", o->v0, kImpactSpeedHelp);
  cmd->add_option("--St", o->St, "Stokes number (instead of --v0), > 0, its v0 in range as for --v0");
  cmd->add_option("--set", o->sets,
                  "override a key, table.key=value (sph.* too; repeatable; ranges in docs/case-file.md)");
  cmd->add_option("--out", o->out, "output folder (default sph-results)");
  cmd->add_flag("--quiet", o->quiet, "no progress line (default: progress on stderr)");
  cmd->add_flag("--json", o->json, "print the summary as one JSON object on stdout (default: text)");
  cmd->callback([o] {
    const sph::SphRun run = plan_from(*o);
    if (!o->quiet) {
      fmt::print(stderr, "sph: about {:.3g} particles, {} OpenMP thread{} ({})\n", run.particles, run.threads,
                 run.threads == 1 ? "" : "s",
                 run.settings.threads > 0 ? "sph.threads" : "chosen from the cores and the load");
    }
    io::OutputFolder out(o->out, "--out");
    ProgressReporter progress("sph", o->quiet);
    print_run(sph::run_collision(run, o->out, std::ref(progress)), o->out, o->json);
    out.keep();
  });
}

void register_sph_study_command(CLI::App& app) {
  auto o = std::make_shared<SphOptions>();
  o->out = "sph-study";
  CLI::App* cmd = app.add_subcommand("sph-study",
                                     "SPH collisions over a grid of spacings, C0 and density scales: e extrapolated "
                                     "to a vanishing spacing, peak pressures, pressure fields, the matched reference");
  cmd->add_option("case", o->file, "TOML case file with an optional [sph] table");
  cmd->add_option("--v0", o->v0, kImpactSpeedHelp);
  cmd->add_option("--St", o->St, "Stokes number (instead of --v0), > 0, its v0 in range as for --v0");
  cmd->add_option("--spacings", o->spacings,
                  "particle spacings [m], comma separated, each resolving the film with three particles (sph.spacing's "
                  "range); required unless --reanalyse")
      ->delimiter(',');
  cmd->add_option("--reanalyse", o->reanalyse,
                  "analyse the study in this folder again (extrapolation, summary, plots) without rerunning it "
                  "(default: run the study)");
  cmd->add_option("--c0-factors", o->c0_factors,
                  "C0 / v0 values, comma separated, in sph.c0_factor's range (default: the case's sph.c0_factor)")
      ->delimiter(',');
  cmd->add_option(
         "--density-scales", o->density_scales,
         "fluid density multipliers k, comma separated, in sph.density_scale's range (default: sph.density_scale)")
      ->delimiter(',');
  cmd->add_option("--geometry", o->geometry,
                  "sphere-sphere, sphere-plane, rough-plane-3d or rough-spheres-3d (default: sph.geometry)");
  cmd->add_option("--set", o->sets,
                  "override a key, table.key=value (sph.* too; repeatable; ranges in docs/case-file.md)");
  cmd->add_option("--out", o->out, "output folder (default sph-study)");
  cmd->add_flag("--quiet", o->quiet, "no progress line (default: progress on stderr)");
  cmd->add_flag("--json", o->json, "print study.json on stdout (default: a table)");
  cmd->callback([o] {
    if (o->reanalyse) {
      if (!o->file.empty() || !o->spacings.empty()) {
        throw InputError("--reanalyse DIR takes no case file and no --spacings (it reads the study's own)");
      }
      print_study(sph::reanalyse_study(*o->reanalyse), *o->reanalyse, o->json);
      return;
    }
    if (o->file.empty()) throw InputError("sph-study: the case file is missing (or give --reanalyse DIR)");
    if (o->spacings.empty())
      throw InputError("--spacings is missing; allowed: one spacing or more [m], comma separated");
    const Planned p = read_inputs(*o);
    std::vector<sph::SphRun> plans =
        sph::plan_study(p.c, p.v0, p.settings, {o->spacings, o->c0_factors, o->density_scales});
    const Ranks& ranks = Ranks::world();
    if (ranks.size() > 1) {  // the ranks on one machine share its cores
      for (sph::SphRun& r : plans) {
        if (r.settings.threads == 0) r.threads = std::max(1, r.threads / ranks.local_size());
      }
    }
    const bool quiet = o->quiet || !ranks.root();
    if (!quiet) {
      double particles = 0.0;
      for (const sph::SphRun& r : plans) particles += r.particles;
      fmt::print(stderr,
                 "sph-study: {} runs, about {:.3g} particles in all, {} OpenMP thread(s) for the largest, {} rank{}\n",
                 plans.size(), particles, plans.back().threads, ranks.size(), ranks.size() == 1 ? "" : "s");
    }
    // rank 0 checks the folder and tells every rank, so that a bad --out stops them all alike
    std::string refusal;
    if (ranks.root()) {
      try {
        io::OutputFolder out(o->out, "--out");
        out.keep();  // checked before the runs; a study that stops keeps its finished runs for --reanalyse
      } catch (const InputError& e) {
        refusal = e.what();
      }
    }
    refusal = ranks.broadcast(refusal);
    if (!refusal.empty()) throw InputError(refusal);
    ProgressReporter progress("sph-study", quiet);
    const sph::StudyShare share{ranks.rank(), ranks.size(),
                                [&ranks](const std::string& bytes) { return ranks.gather(bytes); },
                                [&ranks] { ranks.barrier(); }};
    const sph::StudyResult result = sph::run_study(std::move(plans), o->out, std::ref(progress), share);
    if (ranks.root()) print_study(result, o->out, o->json);
  });
}

}  // namespace pendular::cli
