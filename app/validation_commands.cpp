#include "app/validation_commands.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <sstream>

#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "reference/closed_form.hpp"
#include "src/case_io.hpp"
#include "app/data_files.hpp"
#include "app/discrepancy_command.hpp"
#include "app/option_checks.hpp"
#include "app/progress.hpp"
#include "pendular/errors.hpp"
#include "src/io/atomic_file.hpp"
#include "src/io/metadata.hpp"
#include "src/io/table.hpp"
#include "validation/drainage.hpp"
#include "validation/film.hpp"
#include "validation/fit_plot.hpp"
#include "validation/fitting.hpp"
#include "validation/synthesize.hpp"
#include "validation/tracking.hpp"
#include "validation/validation_report.hpp"

namespace pendular::cli {
namespace {

void add_track(CLI::App& app) {
  struct Options {
    std::string file;
    std::optional<double> fps;
    std::optional<std::string> case_file, preset;
    std::vector<std::string> sets;
    validation::TrackSettings settings;
    bool json = false;
  };
  auto o = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand("track", "v0, St and e from tracked positions (seed III.A, Eq. 18)");
  cmd->add_option("TRACKS", o->file, "CSV with columns t (or frame), x_striker, x_target [s, m]")->required();
  cmd->add_option("--fps", o->fps,
                  "frame rate, > 0, for a frame column [1/s] (no default: needed with a frame column, refused with t)");
  cmd->add_option("--case", o->case_file, "case file, for St (default: the built-in default case)");
  cmd->add_option("--preset", o->preset, "preset, for St, instead of --case");
  cmd->add_option("--set", o->sets, "override a case key, table.key=value (repeatable; ranges in docs/case-file.md)");
  cmd->add_option("--sigma-x", o->settings.sigma_x, "position resolution [m], > 0 (default 50e-6)");
  cmd->add_option("--window", o->settings.window, "frames averaged on each side, 50 or more (default 50)");
  cmd->add_option("--guard", o->settings.guard, "frames left out around the collision, 3 or more (default 25)");
  cmd->add_flag("--json", o->json, "print JSON (default: text)");
  cmd->callback([o] {
    if (!o->case_file && !o->preset)
      throw InputError("track: give --case or --preset (St needs the spheres and the liquid)");
    const Case c = load_case({o->case_file, o->preset, o->sets});
    const auto track = validation::read_track(o->file, o->fps);
    const auto r = validation::analyze_track(track, c, o->settings);
    if (o->json) {
      std::cout << nlohmann::json{{"v0", r.v0},
                                  {"v0_sigma", r.v0_sigma},
                                  {"St", r.St},
                                  {"St_sigma", r.St_sigma},
                                  {"e", r.e},
                                  {"e_sigma", r.e_sigma},
                                  {"v_separation", r.vf},
                                  {"v_separation_sigma", r.vf_sigma},
                                  {"t_collision", r.t_collision},
                                  {"pre_frames", r.pre_frames},
                                  {"post_frames", r.post_frames},
                                  {"sigma_x", o->settings.sigma_x},
                                  {"case", to_json(c)}}
                       .dump(2)
                << '\n';
    } else {
      fmt::print("v0 = {:.6g} +- {:.2g} m/s ({} frames), St = {:.5g} +- {:.2g}\n", r.v0, r.v0_sigma, r.pre_frames, r.St,
                 r.St_sigma);
      fmt::print("e = {:.5g} +- {:.2g} ({} frames after the collision at t = {:.6g} s)\n", r.e, r.e_sigma,
                 r.post_frames, r.t_collision);
    }
  });
}

void add_synthesize_track(CLI::App& app) {
  struct Options {
    std::optional<std::string> case_file, preset;
    std::vector<std::string> sets;
    double v0 = 0.3, fps = 5000, sigma_x = 50e-6;
    int before = 120, after = 120;
    std::uint64_t seed = 1;
    std::string out;
  };
  auto o = std::make_shared<Options>();
  CLI::App* cmd =
      app.add_subcommand("synthesize-track", "a tracked collision made by the reference solver, with noise");
  cmd->add_option("--case", o->case_file, "case file (default: the built-in default case)");
  cmd->add_option("--preset", o->preset, "preset, instead of --case");
  cmd->add_option("--set", o->sets, "override a case key, table.key=value (repeatable; ranges in docs/case-file.md)");
  cmd->add_option("--v0", o->v0, "impact speed [m/s], as for collide --v0 (default 0.3)");
  cmd->add_option("--fps", o->fps, "frame rate [1/s], > 0 (default 5000)");
  cmd->add_option("--sigma-x", o->sigma_x, "Gaussian position noise [m], >= 0 (default 50e-6)");
  cmd->add_option("--frames-before", o->before, "frames before film contact, 1 to 1000000 (default 120)");
  cmd->add_option("--frames-after", o->after, "frames after film contact, 1 to 1000000 (default 120)");
  cmd->add_option("--seed", o->seed, "random seed, 0 to 2^64 - 1 (default 1)")->check(seed_range());
  cmd->add_option("--out", o->out, "output CSV")->required();
  cmd->callback([o] {
    const Case c = load_case({o->case_file, o->preset, o->sets});
    if (!(o->v0 > 0 && std::isfinite(o->v0)))
      throw InputError(fmt::format("--v0 = {} is out of range; allowed: > 0", o->v0));
    validate_impact_speed(c, o->v0, fmt::format("--v0 = {}", o->v0));
    if (!(o->fps > 0 && std::isfinite(o->fps)))
      throw InputError(fmt::format("--fps = {} is out of range; allowed: > 0", o->fps));
    if (!(o->sigma_x >= 0)) throw InputError(fmt::format("--sigma-x = {} is out of range; allowed: >= 0", o->sigma_x));
    // a stated limit: 10^6 frames a side is 200 s of film at 5000 fps, 48 MB of track in memory
    for (const auto& [name, frames] :
         {std::pair{"--frames-before", o->before}, std::pair{"--frames-after", o->after}}) {
      if (frames < 1 || frames > 1'000'000)
        throw InputError(fmt::format("{} = {} is out of range; allowed: 1 to 1000000 frames", name, frames));
    }
    io::check_output_file(o->out, "--out");
    const auto t = validation::synthetic_track(c, o->v0, o->fps, o->sigma_x, o->before, o->after, o->seed);
    io::AtomicFile file(o->out, "--out");
    {
      std::ofstream out(file.temp());
      out << fmt::format(
          "# synthetic track: pendular reference, case {}, v0 = {} m/s, {} fps, sigma_x = {} m, seed {}\n", c.name,
          o->v0, o->fps, o->sigma_x, o->seed);
      out << "t,x_striker,x_target\n";
      for (std::size_t i = 0; i < t.t.size(); ++i) {
        out << fmt::format("{:.17g},{:.17g},{:.17g}\n", t.t[i], t.x_striker[i], t.x_target[i]);
      }
    }
    file.commit();
  });
}

nlohmann::json fit_json(const validation::FitResult& f) {
  nlohmann::json points = nlohmann::json::array();
  for (std::size_t i = 0; i < f.St.size(); ++i) {
    points.push_back({{"series", f.point_series[i]},
                      {"St", f.St[i]},
                      {"e", f.e_measured[i]},
                      {"e_model", f.e_model[i]},
                      {"sigma", f.sigma[i]},
                      {"residual", f.residual[i]}});
  }
  // residuals per series: chi2 and mean residual (in sigmas) of each series' points
  std::map<std::string, std::pair<double, int>> per_series;
  std::map<std::string, double> mean_residual;
  for (std::size_t i = 0; i < f.St.size(); ++i) {
    auto& [chi2, count] = per_series[f.point_series[i]];
    chi2 += f.residual[i] * f.residual[i];
    ++count;
    mean_residual[f.point_series[i]] += f.residual[i];
  }
  nlohmann::json series = nlohmann::json::object();
  for (const auto& [name, value] : per_series) {
    series[name] = {
        {"points", value.second}, {"chi2", value.first}, {"mean_residual", mean_residual[name] / value.second}};
  }
  return {{"param", validation::to_string(f.param)},
          {"series", f.series},
          {"value", f.value},
          {"residuals_per_series", series},
          {"stderr", f.stderr_value},
          {"chi2", f.chi2},
          {"dof", f.dof},
          {"chi2_dof", f.chi2_dof},
          {"weighted", f.weighted},
          {"iterations", f.iterations},
          {"points", points}};
}

void add_fit(CLI::App& app) {
  struct Options {
    std::string data, param, plot_dir;
    bool per_series = false, json = false;
  };
  auto o = std::make_shared<Options>();
  CLI::App* cmd =
      app.add_subcommand("fit", "fit P_gt or the constant h_min to measured (St, e) (GSL multifit_nlinear)");
  cmd->add_option("--data", o->data, "measured-data CSV")->required();
  cmd->add_option("--param", o->param, "glass_transition_pressure | roughness")->required();
  cmd->add_flag("--per-series", o->per_series, "fit each series on its own");
  cmd->add_option("--plot", o->plot_dir, "folder for the e(St) plot with the measured points (default: no plot)");
  cmd->add_flag("--json", o->json, "print JSON (default: text)");
  cmd->callback([o] {
    const auto param = validation::parse_fit_parameter(o->param);
    std::optional<io::OutputFolder> plot;
    if (!o->plot_dir.empty()) plot.emplace(o->plot_dir, "--plot");
    const auto points = validation::read_measurements(o->data);
    std::vector<validation::FitResult> fits;
    if (o->per_series) {
      std::map<std::string, std::vector<validation::Measurement>> by_series;
      for (const auto& m : points) by_series[m.series].push_back(m);
      for (auto& [series, rows] : by_series) {
        auto f = validation::fit_parameter(rows, param);
        f.series = series;
        fits.push_back(f);
      }
    } else {
      fits.push_back(validation::fit_parameter(points, param));
    }
    if (plot) {
      validation::write_fit_plot(plot->path(), points, fits);
      plot->keep();
    }
    if (o->json) {
      nlohmann::json j = fit_json(fits.front());
      if (o->per_series) {  // the joint fit at the top, each series' own fit under per_series
        j = fit_json(validation::fit_parameter(points, param));
        j["per_series"] = nlohmann::json::array();
        for (const auto& f : fits) j["per_series"].push_back(fit_json(f));
      }
      j["data"] = o->data;
      j["build"] = io::build_metadata();
      std::cout << j.dump(2) << '\n';
    } else {
      for (const auto& f : fits) {
        fmt::print("{} ({}): {:.6g} +- {:.3g}, chi2/dof = {:.4g} ({} points, {})\n", validation::to_string(f.param),
                   f.series, f.value, f.stderr_value, f.chi2_dof, f.St.size(), f.weighted ? "weighted" : "unweighted");
      }
    }
  });
}

void add_film(CLI::App& app) {
  struct Options {
    std::vector<std::string> images;
    validation::FilmSettings settings;
    std::optional<std::string> times;
    double interval = 3.0;
    std::string out;
    bool json = false;
  };
  auto o = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand("film", "film thickness from backlit silhouettes (seed III.C, Eq. 19)");
  cmd->add_option("IMAGE", o->images, "images in time order")->required();
  cmd->add_option("--pixel-size", o->settings.pixel_size, "pixel scale [m/pixel], > 0")->required();
  cmd->add_option("--radius", o->settings.radius, "sphere radius R [m], > 0")->required();
  cmd->add_option("--microsphere-radius", o->settings.microsphere_radius,
                  "median radius R_m of the microspheres [m], >= 0; adds R_m + 2R_m/3 (Eq. 19) (default 0)");
  cmd->add_option("--times", o->times, "image times [s], comma list (default: 0, interval, 2 interval, ...)");
  cmd->add_option("--interval", o->interval, "time between images [s], > 0 (default 3, as in the seed)");
  cmd->add_option("--out", o->out, "folder for the drainage curve h0(t), CSV and plot (default: none)");
  cmd->add_flag("--json", o->json, "print JSON (default: text)");
  cmd->callback([o] {
    std::vector<double> times;
    if (o->times) {
      std::stringstream ss(*o->times);
      for (std::string item; std::getline(ss, item, ',');) {
        try {
          times.push_back(std::stod(item));
        } catch (const std::exception&) {
          throw InputError(fmt::format("--times = \"{}\": \"{}\" is not a number", *o->times, item));
        }
      }
      if (times.size() != o->images.size()) {
        throw InputError(fmt::format("--times has {} values for {} images", times.size(), o->images.size()));
      }
    } else {
      if (!(std::isfinite(o->interval) && o->interval > 0.0))
        throw InputError(fmt::format("--interval = {} is out of range; allowed: > 0 s", o->interval));
      for (std::size_t i = 0; i < o->images.size(); ++i) times.push_back(o->interval * static_cast<double>(i));
    }
    for (std::size_t i = 0; i < times.size(); ++i) {
      if (!std::isfinite(times[i]) || (i > 0 && !(times[i] > times[i - 1]))) {
        throw InputError(fmt::format(
            "--times: value {} ({}) {}; allowed: finite times that increase from image to image", i + 1, times[i],
            std::isfinite(times[i]) ? fmt::format("does not come after {}", times[i - 1]) : "is not finite"));
      }
    }
    std::optional<io::OutputFolder> out;
    if (!o->out.empty()) out.emplace(o->out, "--out");
    std::vector<validation::FilmResult> results;
    for (const auto& image : o->images) results.push_back(validation::measure_film(image, o->settings));
    nlohmann::json j = nlohmann::json::array();
    for (std::size_t i = 0; i < results.size(); ++i) {
      const auto& r = results[i];
      j.push_back({{"image", o->images[i]},
                   {"time", times[i]},
                   {"thickness", r.thickness},
                   {"thickness_sigma", r.thickness_sigma},
                   {"outer_radius", r.outer_radius},
                   {"centre_px", {r.centre_x, r.centre_y}},
                   {"otsu_threshold", r.otsu_threshold}});
    }
    if (out) {
      validation::write_drainage(out->path(), o->images, times, results, o->settings);
      out->keep();
    }
    if (o->json) {
      std::cout << j.dump(2) << '\n';
    } else {
      for (const auto& item : j) {
        fmt::print("{}: t = {:g} s, h0 = {:.2f} +- {:.2f} um\n", item["image"].get<std::string>(),
                   item["time"].get<double>(), item["thickness"].get<double>() * 1e6,
                   item["thickness_sigma"].get<double>() * 1e6);
      }
    }
  });
}

void add_validate(CLI::App& app) {
  auto folder = std::make_shared<std::string>("validation-report");
  CLI::App* cmd = app.add_subcommand("validate", "the validation report: the seed's measurements against the model");
  cmd->add_option("--out", *folder, "report folder (default: validation-report)");
  cmd->callback([folder] { run_validation_report(*folder); });
}

}  // namespace

void add_synthesize(CLI::App& app) {
  struct Options {
    std::string design, out;
    std::optional<std::uint64_t> seed;
    std::vector<std::string> sets;
    bool json = false;
  };
  auto o = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand("synthesize",
                                     "synthetic measured data from a design: the reference solver under "
                                     "a truth model (effects on), tracking noise, per-series offsets");
  cmd->add_option("--design", o->design, "design TOML (README, \"Synthetic data\")")->required();
  cmd->add_option("--out", o->out, "measured-data CSV to write")->required();
  cmd->add_option("--seed", o->seed, "random seed, 0 to 2^64 - 1 (overrides the design's)")->check(seed_range());
  cmd->add_option("--set", o->sets, "override the truth model, model.key=value or model.effects.id=value");
  cmd->add_flag("--json", o->json, "print a JSON summary (default: a line of text)");
  cmd->callback([o] {
    if (std::filesystem::path(o->out).extension() != ".csv") {
      throw InputError("--out " + o->out + " must end in .csv (the measured-data format)");
    }
    io::check_output_file(o->out, "--out");
    validation::Design design = validation::read_design(o->design, o->sets);
    if (o->seed) design.seed = *o->seed;
    ProgressReporter progress("synthesize", false);
    const auto rows = validation::synthesize(design, std::ref(progress));
    validation::write_measurements(o->out, rows, design);
    nlohmann::json j = {{"out", o->out},
                        {"rows", rows.size()},
                        {"series", design.series.size()},
                        {"seed", design.seed},
                        {"speed_sigma", validation::speed_sigma(design.noise)}};
    if (o->json)
      std::cout << j.dump(2) << '\n';
    else
      fmt::print("wrote {} rows in {} series to {} (seed {})\n", rows.size(), design.series.size(), o->out,
                 design.seed);
  });
}

void run_validation_report(const std::string& folder) {
  io::OutputFolder out(folder, "--out");
  validation::write_validation_report(folder, data_file("seed_measurements.csv"));
  out.keep();
  fmt::print("wrote {} (report.md, report.json, fig3_hgt.png)\n", folder);
}

void register_validation_commands(CLI::App& app) {
  add_synthesize(app);
  add_track(app);
  add_synthesize_track(app);
  add_fit(app);
  add_validate(app);
  add_film(app);
  add_discrepancy(app);
}

}  // namespace pendular::cli
