#include "sph/study.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <stdexcept>
#include <tuple>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "src/case_io.hpp"
#include "pendular/errors.hpp"
#include "src/io/atomic_file.hpp"
#include "src/io/gnuplot.hpp"
#include "src/io/metadata.hpp"
#include "src/io/row_table.hpp"
#include "sph/json_number.hpp"
#include "sph/power_fit.hpp"

namespace pendular::sph {
namespace {

constexpr std::size_t max_runs = 200;

}  // namespace

double ExtrapolationFit::value_at(double dx) const { return PowerFit{coefficients, powers}.value_at(dx); }

namespace {

/// A fit of e against the spacing (power_fit) under its name and assumption; e0 its first coefficient.
ExtrapolationFit least_squares(std::string name, std::string assumption, const std::vector<double>& dx,
                               const std::vector<double>& e, const std::vector<double>& powers) {
  const PowerFit p = fit_powers(dx, e, powers);
  ExtrapolationFit fit;
  fit.name = std::move(name);
  fit.assumption = std::move(assumption);
  fit.spacings = dx;
  fit.e0 = p.coefficients.front();
  fit.standard_error = p.standard_error;
  fit.rms_residual = p.rms_residual;
  fit.coefficients = p.coefficients;
  fit.powers = p.powers;
  return fit;
}

/// The finest k points (smallest spacings) of a series sorted coarse to fine.
std::pair<std::vector<double>, std::vector<double>> finest(const std::vector<double>& dx, const std::vector<double>& e,
                                                           std::size_t k) {
  const std::size_t from = dx.size() - std::min(k, dx.size());
  return {std::vector<double>(dx.begin() + static_cast<std::ptrdiff_t>(from), dx.end()),
          std::vector<double>(e.begin() + static_cast<std::ptrdiff_t>(from), e.end())};
}

nlohmann::json fit_json(const ExtrapolationFit& f) {
  return {{"name", f.name},
          {"assumption", f.assumption},
          {"spacings", f.spacings},
          {"e0", f.e0},
          {"standard_error", f.standard_error},
          {"rms_residual", f.rms_residual},
          {"defensible", f.defensible},
          {"coefficients", f.coefficients},
          {"powers", f.powers}};
}

std::string run_name(const SphRun& r) {
  return fmt::format("sph_dx{:.4g}um_c{:.4g}_k{:.4g}", 1e6 * r.spec.numerics.spacing, r.settings.c0_factor,
                     r.settings.density_scale);
}

/// The work of a run in particle-steps: its particles times its steps, the steps as four film
/// crossings (a collision's usual length, measured) over the acoustic or viscous step.
double estimated_work(const SphRun& r) {
  const double h = r.spec.numerics.h_ratio * r.spec.numerics.spacing;
  const double nu = r.spec.fluid.viscosity / r.spec.fluid.density;
  const double dt = std::min(r.spec.numerics.cfl * h / (1.1 * r.spec.fluid.sound_speed),
                             r.spec.numerics.viscous_step(r.spatial ? 3 : 2, h, nu));
  const double crossing = r.spec.gap / r.spec.speed;
  return r.particles * std::min(4.0 * crossing, r.end_time) / dt;
}

/// What k > 1 kept in a study's [sph] settings; a study written before the key kept C0.
std::string mass_scaling_of(const nlohmann::json& sph_settings) {
  return sph_settings.value("mass_scaling", std::string("sound-speed"));
}

/// The fit of e against k (density_scale_fit.hpp) at each (spacing, C0) with rebounds at two k or
/// more, k = 1 among them if run; none unless k kept the film's stiffness (with C0 kept, k also
/// makes the film k times stiffer, and e is not linear in k).
/// reynolds_per_k: rho v0 h0 / mu of the real liquid, the film's Reynolds number at k = 1.
std::vector<DensityScaleFit> fit_density_scales(const std::vector<StudyRow>& rows, bool stiffness_kept,
                                                double reynolds_per_k) {
  if (!stiffness_kept) return {};
  std::map<std::pair<double, double>, std::map<double, double>> by_k;  // (spacing, C0) -> k -> e
  for (const StudyRow& r : rows) {
    if (r.outcome == "rebound" && std::isfinite(r.e)) by_k[{r.spacing, r.c0_factor}].emplace(r.density_scale, r.e);
  }
  std::vector<DensityScaleFit> out;
  for (const auto& [key, runs] : by_k) {
    if (runs.size() < 2) continue;
    std::vector<double> k, e;
    for (const auto& [scale, value] : runs) {
      k.push_back(scale);
      e.push_back(value);
    }
    DensityScaleFit f = fit_density_scale(k, e);
    f.spacing = key.first;
    f.c0_factor = key.second;
    f.reynolds_number = reynolds_per_k * f.density_scales.back();
    out.push_back(std::move(f));
  }
  return out;
}

nlohmann::json density_scale_fit_json(const DensityScaleFit& f) {
  return {{"spacing", f.spacing},
          {"c0_factor", f.c0_factor},
          {"density_scales", f.density_scales},
          {"e", f.e},
          {"e_at_real_density", f.e_at_real_density},
          {"slope", f.slope},
          {"rms_residual", f.rms_residual},
          {"sigma", f.sigma},
          {"linearity_checked", f.e.size() >= 3},
          {"quadratic_e_at_real_density", number_or_null(f.quadratic_e_at_real_density)},
          {"reynolds_number_at_largest_k", number_or_null(f.reynolds_number)}};
}

/// The extrapolation of each (C0, k) series with two or more rebounds.
std::vector<Extrapolation> extrapolate_series(const std::vector<StudyRow>& rows) {
  std::map<std::pair<double, double>, std::vector<const StudyRow*>> series;
  for (const StudyRow& r : rows) {
    if (r.outcome == "rebound") series[{r.c0_factor, r.density_scale}].push_back(&r);
  }
  std::vector<Extrapolation> out;
  for (auto& [key, points] : series) {
    std::sort(points.begin(), points.end(),
              [](const StudyRow* a, const StudyRow* b) { return a->spacing > b->spacing; });
    std::vector<double> dx, e;
    for (const StudyRow* r : points) {
      if (!dx.empty() && dx.back() == r->spacing) continue;
      dx.push_back(r->spacing);
      e.push_back(r->e);
    }
    if (dx.size() < 2) continue;
    Extrapolation x = extrapolate(dx, e);
    x.c0_factor = key.first;
    x.density_scale = key.second;
    out.push_back(std::move(x));
  }
  return out;
}

/// The series the headline figures come from: the most points, then the largest C0, then k = 1.
const Extrapolation* headline(const std::vector<Extrapolation>& xs) {
  const Extrapolation* best = nullptr;
  for (const Extrapolation& x : xs) {
    auto rank = [](const Extrapolation& y) {
      return std::make_tuple(y.fits.front().spacings.size(), -std::abs(y.density_scale - 1.0), y.c0_factor);
    };
    if (!best || rank(x) > rank(*best)) best = &x;
  }
  return best;
}

/// The largest fluid pressure in the frames (the pictures' common colour scale) [Pa], at least 1 Pa.
double frames_peak_pressure(const std::filesystem::path& folder, const std::vector<std::string>& frame_folders) {
  double p = 1.0;
  for (const std::string& f : frame_folders) {
    for (int k = 0; k < 5; ++k) {
      const std::filesystem::path file = folder / f / fmt::format("frame_{}.csv", k);
      if (!std::filesystem::exists(file)) continue;
      const io::Table t = io::read_table(file.string());
      const auto& pressure = std::get<std::vector<double>>(t.columns.at(2).values);
      const auto& owner = std::get<std::vector<double>>(t.columns.at(3).values);
      for (std::size_t i = 0; i < pressure.size(); ++i) {
        if (owner[i] < 0.0) p = std::max(p, pressure[i]);
      }
    }
  }
  return p;
}

/// What the summary and the plots need beyond the rows: the case, the speed, the settings, the
/// pictures' geometry, the frames and the runs' own reference blocks and failures.
struct StudyContext {
  nlohmann::json case_json, sph_json, reference_by_run = nlohmann::json::object(), failures = nlohmann::json::object();
  double v0 = 0.0, St = 0.0, glass_transition_pressure = 0.0, film_thickness = 0.0, zoom = 0.0;
  std::vector<std::string> frame_folders;  ///< runs with pressure-field frames, coarse first
};

void write_plots(const std::filesystem::path& folder, const StudyResult& r, const StudyContext& ctx) {
  // the runs that wrote all five frames (a failed run may have written any few)
  std::vector<std::string> frame_folders;
  for (const std::string& f : ctx.frame_folders) {
    bool all = true;
    for (int k = 0; k < 5; ++k) all = all && std::filesystem::exists(folder / f / fmt::format("frame_{}.csv", k));
    if (all) frame_folders.push_back(f);
  }
  // e against the spacing per series, with each series' first-order extrapolation (none without a finite e)
  const bool any_e =
      std::any_of(r.rows.begin(), r.rows.end(), [](const StudyRow& row) { return std::isfinite(row.e); });
  if (any_e) {
    // each series' compressible film, the limit dx -> 0 of its fluid, at dx = 0
    // (drawn at e = 0 unless it rebounds; a film that reaches contact has no e and is not drawn)
    std::vector<FilmLimit> limits = film_limits(r.rows, ctx.reference_by_run);
    std::erase_if(limits, [](const FilmLimit& f) { return !f.film["e"].is_number(); });
    // the real liquid's e at each spacing from the fits in k, one series per C0
    std::map<double, std::vector<const DensityScaleFit*>> real_density;
    for (const DensityScaleFit& f : r.density_scale_fits) real_density[f.c0_factor].push_back(&f);
    // the key below the plot, a line an entry: the canvas grows with it
    const std::size_t entries =
        std::max<std::size_t>(1, 3 * r.extrapolations.size()) + limits.size() + real_density.size();
    std::ofstream gp(folder / "sph_e.gp");
    gp << "# e against the SPH spacing per (C0, k) with the extrapolation to dx -> 0; written by pendular sph-study\n"
          "set datafile separator ','\nset datafile commentschars '#'\n"
       << fmt::format("set terminal pngcairo size 900,{}\n", 600 + 24 * entries)
       << "set encoding utf8\nset output 'sph_e.png'\n"
          "set xlabel 'SPH particle spacing [µm]'\nset ylabel 'coefficient of restitution e'\nset key below left Left "
          "reverse height 1.5 maxcols 1\n"
          "set xrange [-1:*]\nset yrange [-0.02:*]\n";
    std::string plot = "plot ";
    // what k > 1 kept (runs made before the key kept C0)
    const std::string kept = mass_scaling_of(ctx.sph_json) == "stiffness" ? "ρ0C0² kept" : "C0 kept";
    for (const Extrapolation& x : r.extrapolations) {
      // the headline fit, drawn where e >= 0, and the extrapolated e (clipped at 0) with its sigma
      const auto headline =
          std::find_if(x.fits.begin(), x.fits.end(), [&](const ExtrapolationFit& f) { return f.name == x.headline; });
      std::string curve;
      for (std::size_t j = 0; j < headline->coefficients.size(); ++j) {
        curve +=
            fmt::format("{}{:.10g}*(x*1e-6)**{:g}", j ? " + " : "", headline->coefficients[j], headline->powers[j]);
      }
      const std::string vanishes =
          std::isfinite(x.spacing_at_zero) ? fmt::format(", 0 below {:.2g} um", 1e6 * x.spacing_at_zero) : "";
      plot += fmt::format(
          "'study.csv' using ($2 == {0} && $3 == {1} && $4 >= 0 ? $1*1e6 : 1/0):4 with points pt 7 ps 1.3 "
          "title 'C0 = {0} v0, k = {1}{7}', (({2}) >= 0 ? ({2}) : 1/0) with lines dt 2 title '{3}', "
          "'-' using 1:2:3 with yerrorbars pt 5 ps 1.5 title 'extrapolated: e = {4:.3f} +- {5:.3f}{6}', ",
          x.c0_factor, x.density_scale, curve, headline->name, std::max(0.0, x.e0), x.sigma, vanishes,
          x.density_scale == 1.0 ? "" : " (" + kept + ")");
    }
    if (r.extrapolations.empty()) {
      plot += "'study.csv' using ($1*1e6):4 with points pt 7 title 'SPH', ";
    }
    for (const FilmLimit& f : limits) {
      std::string label = f.film["outcome"].get<std::string>();
      if (label == "rebound") label += fmt::format(", e = {:.3f}", f.film["e"].get<double>());
      label += fmt::format(", closest gap {:.2g} um", 1e6 * f.film["closest_gap"].get<double>());
      plot += fmt::format("'-' using 1:2 with points pt 9 ps 2 title 'compressible film, C0 = {} v0, k = {}: {}', ",
                          f.c0_factor, f.density_scale_list(), label);
    }
    for (const auto& [c0, fits] : real_density) {
      plot += fmt::format(
          "'-' using 1:2:3 with yerrorbars pt 13 ps 1.5 title 'C0 = {} v0, k = 1 from the runs at "
          "several k (e linear in k)', ",
          c0);
    }
    plot.resize(plot.size() - 2);
    gp << plot << "\n";
    for (const Extrapolation& x : r.extrapolations) gp << fmt::format("0,{},{}\ne\n", std::max(0.0, x.e0), x.sigma);
    for (const FilmLimit& f : limits) gp << fmt::format("0,{}\ne\n", f.film["e"].get<double>());
    for (const auto& [c0, fits] : real_density) {
      for (const DensityScaleFit* f : fits) {
        gp << fmt::format("{},{},{}\n", 1e6 * f->spacing, f->e_at_real_density, f->sigma);
      }
      gp << "e\n";
    }
    gp.close();
    io::run_gnuplot(folder, "sph_e.gp");
  }
  // the peak film pressure against the spacing, beside the case's P_gt
  {
    const double p_gt = ctx.glass_transition_pressure;
    std::ofstream gp(folder / "sph_pressure.gp");
    gp << "# the SPH's peak film pressure against its spacing, beside the case's glass-transition pressure\n"
          "set datafile separator ','\nset datafile commentschars '#'\n"
          "set terminal pngcairo size 900,600\nset encoding utf8\nset output 'sph_pressure.png'\n"
          "set xlabel 'SPH particle spacing [µm]'\nset ylabel 'peak film pressure [MPa]'\nset key top right\n"
          "set xrange [0:*]\nset yrange [0:*]\n"
       << fmt::format(
              "plot 'study.csv' using ($1*1e6):($6 > 0 ? $6*1e-6 : 1/0) with points pt 7 ps 1.3 "
              "title 'SPH, largest particle pressure', "
              "'' using ($1*1e6):($13 > 0 ? $13*1e-6 : 1/0) with points pt 5 ps 1.3 "
              "title 'SPH, film centre (mean within 2 dx of the axis)', "
              "{} with lines dt 2 title 'P_gt of the case ({:.3g} MPa)'\n",
              p_gt * 1e-6, p_gt * 1e-6);
  }
  io::run_gnuplot(folder, "sph_pressure.gp");
  // pressure fields at five moments for two resolutions (rows), particles coloured by pressure
  if (frame_folders.empty()) return;
  const double zoom = ctx.zoom, film = ctx.film_thickness;
  // the lower half is the mirror image of the upper, except in the 3D interlocking pair (both computed)
  const bool mirrored = ctx.sph_json.value("alignment", nlohmann::json()) != "interlocking";
  std::ofstream gp(folder / "sph_fields.gp");
  gp << "# pressure fields at five moments of the collision, coarse (top) and fine (bottom); the mirror image\n"
        "# below z = 0 is the other sphere's half. Written by pendular sph-study\n"
        "set datafile separator ','\nset datafile commentschars '#'\n"
        "set terminal pngcairo noenhanced size 2000,"
     << 260 * frame_folders.size() + 60 << "\nset encoding utf8\nset output 'sph_fields.png'\n"
     << fmt::format("set multiplot layout {},5\nset palette rgbformulae 33,13,10\nset cblabel 'p [MPa]'\n",
                    frame_folders.size())
     << fmt::format(
            "set xrange [0:{}]\nset yrange [{}:{}]\nset xlabel 'r (3D: s along x = y) [µm]'\nset ylabel 'z "
            "[µm]'\nunset key\n",
            1e6 * zoom, -0.6e6 * film, 0.6e6 * film)
     << fmt::format("set cbrange [0:{}]\n", 1e-6 * frames_peak_pressure(folder, frame_folders));
  for (const std::string& f : frame_folders) {
    // the run's five moments in the order they came (a coarse film's peak can precede its contact)
    struct Panel {
      std::string file, title;
      double t;
    };
    std::vector<Panel> panels;
    for (int k = 0; k < 5; ++k) {
      const std::string file = f + fmt::format("/frame_{}.csv", k);
      const io::Table t = io::read_table((folder / file).string());
      panels.push_back(
          {file,
           fmt::format("dx = {:.3g} um, {}\\nt = {:.3f} ms, gap = {:.3g} um", 1e6 * t.metadata.value("spacing", 0.0),
                       t.metadata.value("moment", std::string("frame ") + std::to_string(k)),
                       1e3 * t.metadata.value("t", 0.0), 1e6 * t.metadata.value("gap", 0.0)),
           t.metadata.value("t", 0.0)});
    }
    std::stable_sort(panels.begin(), panels.end(), [](const Panel& a, const Panel& b) { return a.t < b.t; });
    for (const Panel& panel : panels) {
      gp << fmt::format("set title \"{}\"\n", panel.title)  // two lines: gnuplot reads \n within double quotes
         << fmt::format(
                "plot '{}' using ($4 < 0 ? $1*1e6 : 1/0):($2*1e6):($3*1e-6) with points pt 7 ps 0.4 palette, "
                "'' using ($4 >= 0 ? $1*1e6 : 1/0):($2*1e6) with points pt 7 ps 0.3 lc rgb 'gray'",
                panel.file);
      if (mirrored) {
        gp << ", '' using ($4 < 0 ? $1*1e6 : 1/0):(-$2*1e6):($3*1e-6) with points pt 7 ps 0.4 palette, "
              "'' using ($4 >= 0 ? $1*1e6 : 1/0):(-$2*1e6) with points pt 7 ps 0.3 lc rgb 'gray'";
      }
      gp << "\n";
    }
  }
  gp << "unset multiplot\n";
  gp.close();
  io::run_gnuplot(folder, "sph_fields.gp");
}

/// The summary, study.csv/h5/json and the plots of a study's rows.
void finish_study(const std::filesystem::path& folder, StudyResult& result, const StudyContext& ctx) {
  result.extrapolations = extrapolate_series(result.rows);
  const nlohmann::json& liquid = ctx.case_json.value("liquid", nlohmann::json::object());
  const double reynolds_per_k = liquid.value("density", std::numeric_limits<double>::quiet_NaN()) * ctx.v0 *
                                ctx.film_thickness /
                                liquid.value("viscosity", std::numeric_limits<double>::quiet_NaN());
  result.density_scale_fits =
      fit_density_scales(result.rows, mass_scaling_of(ctx.sph_json) == "stiffness", reynolds_per_k);
  // the summary: runs, the headline extrapolation, every series' fits, the reference on the matched models
  nlohmann::json& s = result.summary;
  s = nlohmann::json::object();
  const nlohmann::json meta = io::build_metadata();
  for (const auto& [k, v] : meta.items()) s[k] = v;
  s["command"] = "pendular sph-study";
  s["case"] = ctx.case_json;
  s["v0"] = ctx.v0;
  s["St"] = ctx.St;
  s["sph"] = ctx.sph_json;
  s["reference_by_run"] = ctx.reference_by_run;
  if (!ctx.failures.empty()) s["failures"] = ctx.failures;
  double peak_max = 0.0;
  for (const StudyRow& r : result.rows) peak_max = std::max(peak_max, r.peak_pressure);
  s["peak_pressure_max"] = peak_max;
  s["runs"] = nlohmann::json::array();
  for (const StudyRow& r : result.rows) {
    s["runs"].push_back({{"spacing", r.spacing},
                         {"c0_factor", r.c0_factor},
                         {"density_scale", r.density_scale},
                         {"e", number_or_null(r.e)},
                         {"outcome", r.outcome},
                         {"peak_pressure", r.peak_pressure},
                         {"peak_pressure_gap", r.peak_pressure_gap},
                         {"peak_centre_pressure", number_or_null(r.peak_centre_pressure)},
                         {"closest_gap", r.closest_gap},
                         {"particles", r.particles},
                         {"steps", r.steps},
                         {"wall_s", r.wall_s},
                         {"folder", r.folder}});
  }
  s["extrapolations"] = nlohmann::json::array();
  for (const Extrapolation& x : result.extrapolations) {
    nlohmann::json fits = nlohmann::json::array();
    for (const ExtrapolationFit& f : x.fits) fits.push_back(fit_json(f));
    s["extrapolations"].push_back({{"c0_factor", x.c0_factor},
                                   {"density_scale", x.density_scale},
                                   {"e0", x.e0},
                                   {"spacing_at_zero", number_or_null(x.spacing_at_zero)},
                                   {"sigma", x.sigma},
                                   {"from_fit", x.headline},
                                   {"fits", fits}});
  }
  s["extrapolation_rule"] =
      "per (C0, k) series of rebounds: e0 of the first-order fit on all points if defensible (rms residual at most "
      "twice the best all-points fit's, or below 0.002), else of the defensible all-points fit with the smallest "
      "residual; sigma = max(its standard error, the largest distance of a defensible fit's e0 from it); the fits "
      "on the finest points are always defensible";
  s["density_scale_fits"] = nlohmann::json::array();
  for (const DensityScaleFit& f : result.density_scale_fits)
    s["density_scale_fits"].push_back(density_scale_fit_json(f));
  s["density_scale_rule"] =
      "per (spacing, C0) with rebounds at two k or more (k = 1 among them if run; only where k kept the film's "
      "stiffness, mass_scaling = stiffness): e linear in k (the fluid's inertia, first order in the film's "
      "Reynolds number k rho v0 h0 / mu, which it assumes well below one), e = e1 + slope (k - 1) by least squares, e1 "
      "the real liquid's; sigma = max(e1's standard "
      "error, its distance from the quadratic fit's e1 (three k or more; with two, linearity is assumed), 0.0025 (the "
      "largest distance measured between this fit and runs at k = 1, 2.1e-3, rounded up))";
  if (const Extrapolation* best = headline(result.extrapolations)) {
    const Extrapolation* h = best;
    // e >= 0: a fit that extrapolates below zero says the converged SPH agglomerates
    s["e_extrapolated"] = std::max(0.0, h->e0);
    s["e_extrapolated_unclipped"] = h->e0;
    s["e_extrapolated_sigma"] = h->sigma;
    s["e_vanishes_below_spacing"] = number_or_null(h->spacing_at_zero);
    s["e_extrapolated_series"] = {{"c0_factor", h->c0_factor}, {"density_scale", h->density_scale}};
  } else {
    s["e_extrapolated"] = nullptr;
    s["e_extrapolated_sigma"] = nullptr;
  }
  // the reference on the matched models of the finest rebound of the headline series
  s["reference"] = nlohmann::json::object();
  const Extrapolation* h = headline(result.extrapolations);
  double finest_rebound = std::numeric_limits<double>::infinity();
  for (const StudyRow& r : result.rows) {
    const std::string name = r.folder.substr(5);
    const bool in_series = !h || (r.c0_factor == h->c0_factor && r.density_scale == h->density_scale);
    if (in_series && r.outcome != "failed" && r.spacing < finest_rebound && s["reference_by_run"].contains(name)) {
      finest_rebound = r.spacing;
      s["reference"] = s["reference_by_run"][name];
      s["reference_run"] = name;
    }
  }
  // the three appear together or not at all (a failure writing one leaves none of them)
  const io::Table table = io::row_table(result.rows, study_schema(), s);
  io::AtomicFile csv(folder / "study.csv"), h5(folder / "study.h5"), json(folder / "study.json");
  io::write_table(csv, table);
  io::write_table(h5, table);
  std::ofstream(json.temp()) << s.dump(2) << '\n';
  csv.commit();
  h5.commit();
  json.commit();
  write_plots(folder, result, ctx);
}

}  // namespace

const io::RowSchema<StudyRow>& study_schema() {
  static const io::RowSchema<StudyRow> schema = {
      {"spacing", "m", "SPH particle spacing", &StudyRow::spacing},
      {"c0_factor", "-", "artificial speed of sound over v0", &StudyRow::c0_factor},
      {"density_scale", "-", "fluid density multiplier k", &StudyRow::density_scale},
      {"e", "-", "coefficient of restitution (film-exit read-out); NaN when the run failed or was cut while separating",
       &StudyRow::e},
      {"outcome", "-", "rebound, agglomerated, separating (cut by end_time) or failed", &StudyRow::outcome},
      {"peak_pressure", "Pa", "largest fluid pressure until the pair starts to separate", &StudyRow::peak_pressure},
      {"peak_pressure_gap", "m", "the gap at the peak pressure", &StudyRow::peak_pressure_gap},
      {"closest_gap", "m", "smallest gap (negative: solid overlap)", &StudyRow::closest_gap},
      {"particles", "-", "particles at the end (fluid and walls)", &StudyRow::particles},
      {"steps", "-", "time steps", &StudyRow::steps},
      {"wall_s", "s", "wall-clock time of the run", &StudyRow::wall_s},
      {"folder", "-", "the run's results, relative to the study's folder", &StudyRow::folder},
      {"peak_centre_pressure", "Pa", "largest mean pressure of the fluid within two spacings of the axis",
       &StudyRow::peak_centre_pressure}};
  return schema;
}

Extrapolation extrapolate(const std::vector<double>& spacings, const std::vector<double>& e) {
  if (spacings.size() != e.size() || spacings.size() < 2) {
    throw std::invalid_argument("extrapolate: two or more points, as many spacings as values");
  }
  std::vector<std::size_t> order(spacings.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return spacings[a] > spacings[b]; });
  std::vector<double> dx, y;
  for (std::size_t i : order) {
    dx.push_back(spacings[i]);
    y.push_back(e[i]);
  }
  for (std::size_t i = 1; i < dx.size(); ++i) {
    if (!(dx[i] < dx[i - 1])) throw std::invalid_argument("extrapolate: the spacings must differ");
  }
  Extrapolation x;
  x.fits.push_back(least_squares("linear, all points", "first order in dx: e = e0 + a dx", dx, y, {0.0, 1.0}));
  x.fits.push_back(least_squares("second order, all points", "e = e0 + b dx^2", dx, y, {0.0, 2.0}));
  if (dx.size() >= 3) {
    auto [d2, e2] = finest(dx, y, 2);
    x.fits.push_back(least_squares("linear, finest two", "first order in dx, nearest the limit", d2, e2, {0.0, 1.0}));
  }
  if (dx.size() >= 4) {
    auto [d3, e3] = finest(dx, y, 3);
    x.fits.push_back(least_squares("linear, finest three", "first order in dx, nearest the limit", d3, e3, {0.0, 1.0}));
    x.fits.push_back(least_squares("quadratic, all points", "e = e0 + a dx + b dx^2", dx, y, {0.0, 1.0, 2.0}));
  }
  constexpr double reproducibility = 0.002;  // an SPH e's run-to-run spread (start-up fields, measured)
  double best = std::numeric_limits<double>::infinity();
  for (ExtrapolationFit& f : x.fits) {
    f.all_points = f.spacings.size() == dx.size();
    if (f.all_points && f.spacings.size() > f.coefficients.size()) best = std::min(best, f.rms_residual);
  }
  const ExtrapolationFit* headline = nullptr;
  for (ExtrapolationFit& f : x.fits) {
    f.defensible = !f.all_points || f.rms_residual <= std::max(2.0 * best, reproducibility);
    if (f.all_points && f.defensible &&
        (!headline || (headline != &x.fits.front() && f.rms_residual < headline->rms_residual))) {
      headline = &f;
    }
  }
  if (x.fits.front().defensible) headline = &x.fits.front();
  x.e0 = headline->e0;
  x.sigma = headline->standard_error;
  for (const ExtrapolationFit& f : x.fits) {
    if (f.defensible) x.sigma = std::max(x.sigma, std::abs(f.e0 - x.e0));
  }
  x.headline = headline->name;
  if (x.e0 < 0.0) {  // where the headline fit crosses zero, between 0 and the finest spacing
    auto e_at = [&](double d) { return headline->value_at(d); };
    double lo = 0.0, hi = dx.back();
    if (e_at(hi) > 0.0) {
      for (int k = 0; k < 100; ++k) {
        const double mid = 0.5 * (lo + hi);
        (e_at(mid) > 0.0 ? hi : lo) = mid;
      }
      x.spacing_at_zero = 0.5 * (lo + hi);
    }
  }
  return x;
}

std::vector<SphRun> plan_study(const Case& c, double v0, const SphSettings& base, const StudyGrid& grid) {
  if (grid.spacings.empty()) throw InputError("--spacings is empty; allowed: one spacing or more [m]");
  const std::vector<double> c0s = grid.c0_factors.empty() ? std::vector<double>{base.c0_factor} : grid.c0_factors;
  const std::vector<double> ks =
      grid.density_scales.empty() ? std::vector<double>{base.density_scale} : grid.density_scales;
  const std::size_t runs = grid.spacings.size() * c0s.size() * ks.size();
  if (runs > max_runs) {
    throw InputError(
        fmt::format("--spacings x --c0-factors x --density-scales = {} runs; allowed: at most {}", runs, max_runs));
  }
  std::vector<double> spacings = grid.spacings;
  std::sort(spacings.begin(), spacings.end(), std::greater<>());
  if (std::adjacent_find(spacings.begin(), spacings.end()) != spacings.end()) {
    throw InputError("--spacings repeats a value; allowed: distinct spacings");
  }
  std::vector<SphRun> plans;
  for (double k : ks) {
    for (double c0 : c0s) {
      for (double dx : spacings) {
        SphSettings s = base;
        s.stage = SphStage::collision;
        s.spacing = dx;
        s.c0_factor = c0;
        s.density_scale = k;
        plans.push_back(plan(c, v0, s));
      }
    }
  }
  return plans;
}

std::vector<int> share_runs(const std::vector<SphRun>& plans, int ranks) {
  std::vector<std::size_t> order(plans.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return estimated_work(plans[a]) > estimated_work(plans[b]); });
  std::vector<double> load(static_cast<std::size_t>(std::max(ranks, 1)), 0.0);
  std::vector<int> owner(plans.size(), 0);
  for (std::size_t i : order) {
    const auto least = static_cast<std::size_t>(std::min_element(load.begin(), load.end()) - load.begin());
    owner[i] = static_cast<int>(least);
    load[least] += estimated_work(plans[i]);
  }
  return owner;
}

namespace {

/// A rank's rows for the root, by the study's schema, as CBOR (NaN, the e of a failed run,
/// survives it; JSON text would not).
std::string rows_message(const std::vector<std::pair<std::size_t, StudyRow>>& rows, const nlohmann::json& summary) {
  nlohmann::json j{{"rows", nlohmann::json::array()}, {"summary", summary}};
  for (const auto& [index, r] : rows) j["rows"].push_back({{"index", index}, {"row", io::row_json(r, study_schema())}});
  const std::vector<std::uint8_t> bytes = nlohmann::json::to_cbor(j);
  return {bytes.begin(), bytes.end()};
}

void read_rows_message(const std::string& message, std::vector<StudyRow>& rows, nlohmann::json& summary) {
  const nlohmann::json j = nlohmann::json::from_cbor(message);
  for (const nlohmann::json& e : j.at("rows")) {
    rows.at(e.at("index").get<std::size_t>()) = io::row_from_json(e.at("row"), study_schema());
  }
  for (const char* key : {"reference_by_run", "failures"}) {
    const nlohmann::json part = j.at("summary").value(key, nlohmann::json::object());
    for (const auto& [name, value] : part.items()) summary[key][name] = value;
  }
}

}  // namespace

std::string FilmLimit::density_scale_list() const { return fmt::format("{}", fmt::join(density_scales, ", ")); }

std::vector<FilmLimit> film_limits(const std::vector<StudyRow>& rows, const nlohmann::json& reference_by_run) {
  std::vector<FilmLimit> out;
  auto stiffness = [](const nlohmann::json& film) {
    return film.value("stiffness", std::numeric_limits<double>::quiet_NaN());  // NaN: a failed film, alone
  };
  for (const StudyRow& row : rows) {
    const std::string name = std::filesystem::path(row.folder).filename().string();
    if (!reference_by_run.contains(name) || !reference_by_run[name].contains("compressible_film")) continue;
    const nlohmann::json& f = reference_by_run[name]["compressible_film"];
    // the same film to rounding (rho k (C0 / sqrt k)^2 at every k); a failed one per (C0, k)
    const auto same = std::find_if(out.begin(), out.end(), [&](const FilmLimit& l) {
      if (l.c0_factor != row.c0_factor) return false;
      if (std::isnan(stiffness(f)) || std::isnan(stiffness(l.film))) {
        return std::isnan(stiffness(f)) && std::isnan(stiffness(l.film)) &&
               l.density_scales.front() == row.density_scale;
      }
      return std::abs(stiffness(l.film) - stiffness(f)) <= 1e-9 * stiffness(f);
    });
    if (same == out.end()) {
      out.push_back({row.c0_factor, {row.density_scale}, f});
    } else if (std::find(same->density_scales.begin(), same->density_scales.end(), row.density_scale) ==
               same->density_scales.end()) {
      same->density_scales.push_back(row.density_scale);
    }
  }
  for (FilmLimit& l : out) std::sort(l.density_scales.begin(), l.density_scales.end());
  return out;
}

StudyResult run_study(std::vector<SphRun> plans, const std::filesystem::path& folder, const StudyProgress& progress,
                      const StudyShare& share) {
  if (share.rank == 0) {
    io::make_output_folder(folder);
    std::filesystem::create_directories(folder / "runs");
  }
  if (share.size > 1) share.barrier();
  const std::vector<int> owner = share_runs(plans, share.size);
  // frames for the coarsest and the finest run of the first series
  const double coarsest = plans.front().spec.numerics.spacing;
  double finest_dx = coarsest;
  for (const SphRun& p : plans) finest_dx = std::min(finest_dx, p.spec.numerics.spacing);
  std::vector<std::string> frame_folders;
  double total = 0.0;  // this rank's
  for (std::size_t i = 0; i < plans.size(); ++i) {
    if (owner[i] == share.rank) total += estimated_work(plans[i]);
  }
  double done = 0.0;
  StudyResult result;
  std::vector<std::pair<std::size_t, StudyRow>> mine;
  for (std::size_t i = 0; i < plans.size(); ++i) {
    SphRun& p = plans[i];
    const std::string name = run_name(p);
    const bool first_series = p.settings.c0_factor == plans.front().settings.c0_factor &&
                              p.settings.density_scale == plans.front().settings.density_scale;
    if (first_series && (p.spec.numerics.spacing == coarsest || p.spec.numerics.spacing == finest_dx)) {
      p.field_frames = true;
      if (std::find(frame_folders.begin(), frame_folders.end(), "runs/" + name) == frame_folders.end()) {
        frame_folders.push_back("runs/" + name);
      }
    }
    if (owner[i] != share.rank) continue;
    StudyRow row;
    row.spacing = p.spec.numerics.spacing;
    row.c0_factor = p.settings.c0_factor;
    row.density_scale = p.settings.density_scale;
    row.folder = "runs/" + name;
    const double work = estimated_work(p);
    const auto start = std::chrono::steady_clock::now();
    auto inner = [&](std::size_t d, std::size_t t) {
      if (progress) progress(static_cast<std::size_t>(1000.0 * (done + work * d / t) / total), 1000);
    };
    try {
      const CollisionRunResult r = run_collision(p, folder / "runs" / name, inner);
      const CollisionReadout& o = *r.collision;
      row.e = o.separating_at_end ? std::numeric_limits<double>::quiet_NaN() : o.e;
      row.outcome = collision_outcome(o);
      row.peak_pressure = o.peak_pressure;
      row.peak_pressure_gap = o.peak_pressure_gap;
      row.peak_centre_pressure = o.peak_centre_pressure;
      row.closest_gap = o.closest_gap;
      row.particles = static_cast<double>(r.particles);
      row.steps = static_cast<double>(r.steps);
      result.summary["reference_by_run"][name] = r.summary.value("reference", nlohmann::json::object());
    } catch (const std::exception& e) {  // NumericalError, or the machine (memory, disk): the study goes on
      row.e = std::numeric_limits<double>::quiet_NaN();
      row.outcome = "failed";
      row.particles = p.particles;
      result.summary["failures"][name] = e.what();
    }
    row.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    done += work;
    mine.emplace_back(i, row);
  }
  if (progress) progress(1000, 1000);
  result.rows.resize(plans.size());
  if (share.size > 1) {
    const std::vector<std::string> parts = share.gather(rows_message(mine, result.summary));
    if (share.rank != 0) return {};
    for (const std::string& part : parts) read_rows_message(part, result.rows, result.summary);
  } else {
    for (auto& [i, row] : mine) result.rows[i] = std::move(row);
  }
  const SphRun& first = plans.front();
  StudyContext ctx;
  ctx.case_json = to_json(first.c);
  ctx.sph_json = settings_json(first);
  ctx.v0 = first.v0;
  ctx.St = stokes_number(first.c, first.v0);
  ctx.glass_transition_pressure = first.c.model.glass_transition_pressure;
  ctx.film_thickness = first.c.liquid.film_thickness;
  ctx.zoom = std::min(first.spec.domain_radius, 8.0 * std::sqrt(first.spec.radius * first.c.liquid.film_thickness));
  ctx.frame_folders = frame_folders;
  ctx.reference_by_run = result.summary.value("reference_by_run", nlohmann::json::object());
  ctx.failures = result.summary.value("failures", nlohmann::json::object());
  finish_study(folder, result, ctx);
  return result;
}

namespace {

/// A study whose run did not finish (no study.csv): its rows from the runs that wrote their
/// summary.json, in the study's order; a run folder without one is listed as incomplete.
StudyResult rows_from_runs(const std::filesystem::path& folder, StudyContext& ctx) {
  StudyResult result;
  nlohmann::json first;
  for (const auto& entry : std::filesystem::directory_iterator(folder / "runs")) {
    if (!entry.is_directory()) continue;
    const std::string name = entry.path().filename().string();
    const std::filesystem::path summary = entry.path() / "summary.json";
    if (!std::filesystem::is_regular_file(summary)) {
      ctx.failures[name] = "incomplete: the run did not finish (no summary.json)";
      continue;
    }
    nlohmann::json j;
    try {
      j = nlohmann::json::parse(std::ifstream(summary));
    } catch (const nlohmann::json::exception& e) {
      throw InputError(fmt::format("--reanalyse: {} is not JSON: {}", summary.string(), e.what()));
    }
    if (!j.contains("e")) continue;  // an approach run, not a collision
    StudyRow r;
    r.spacing = j.at("sph").at("spacing");
    r.c0_factor = j.at("sph").at("c0_factor");
    r.density_scale = j.at("sph").at("density_scale");
    r.e = j.at("e").is_null() ? std::numeric_limits<double>::quiet_NaN() : j.at("e").get<double>();
    r.outcome = j.at("outcome");
    r.peak_pressure = j.at("peak_pressure");
    r.peak_pressure_gap = j.at("peak_pressure_gap");
    r.closest_gap = j.at("closest_gap");
    r.peak_centre_pressure = j.value("peak_centre_pressure", std::numeric_limits<double>::quiet_NaN());
    r.particles = j.at("statistics").at("particles");
    r.steps = j.at("statistics").at("steps");
    // the run's wall time, or (a run written before it was recorded) its files' times
    if (j.contains("wall_s")) {
      r.wall_s = j.at("wall_s");
    } else {
      const auto start = std::filesystem::last_write_time(entry.path() / "particles_0000.vtp");
      r.wall_s = std::chrono::duration<double>(std::filesystem::last_write_time(summary) - start).count();
    }
    r.folder = "runs/" + name;
    ctx.reference_by_run[name] = j.value("reference", nlohmann::json::object());
    if (first.is_null()) first = j;
    result.rows.push_back(r);
  }
  if (result.rows.empty()) throw InputError(fmt::format("--reanalyse: {}/runs has no finished runs", folder.string()));
  std::sort(result.rows.begin(), result.rows.end(), [](const StudyRow& a, const StudyRow& b) {
    return std::make_tuple(a.density_scale, a.c0_factor, -a.spacing) <
           std::make_tuple(b.density_scale, b.c0_factor, -b.spacing);
  });
  ctx.case_json = first.at("case");
  ctx.sph_json = first.at("sph");
  ctx.v0 = first.at("v0");
  ctx.St = first.at("St");
  return result;
}

}  // namespace

StudyResult reanalyse_study(const std::filesystem::path& folder) {
  const std::filesystem::path csv = folder / "study.csv", json = folder / "study.json";
  // a study that did not finish, or whose finish failed after study.csv: from its runs' summaries
  const bool finished = std::filesystem::is_regular_file(csv) && std::filesystem::is_regular_file(json);
  if (!finished && std::filesystem::is_directory(folder / "runs")) {
    StudyContext ctx;
    StudyResult result = rows_from_runs(folder, ctx);
    ctx.glass_transition_pressure = ctx.case_json.at("model").at("glass_transition_pressure");
    ctx.film_thickness = ctx.case_json.at("liquid").at("film_thickness");
    const double radius = ctx.case_json.at("sphere").at("radius");
    ctx.zoom = std::min(ctx.sph_json.at("domain_radius").get<double>(), 8.0 * std::sqrt(radius * ctx.film_thickness));
    const StudyRow& lead = result.rows.front();
    for (const StudyRow& r : result.rows) {
      if (r.c0_factor == lead.c0_factor && r.density_scale == lead.density_scale &&
          std::filesystem::exists(folder / r.folder / "frame_0.csv")) {
        ctx.frame_folders.push_back(r.folder);
      }
    }
    finish_study(folder, result, ctx);
    return result;
  }
  for (const auto& f : {csv, json}) {
    if (!std::filesystem::is_regular_file(f)) {
      throw InputError(fmt::format("--reanalyse {}: {} is missing (not a study folder)", folder.string(), f.string()));
    }
  }
  nlohmann::json old;
  try {
    old = nlohmann::json::parse(std::ifstream(json));
  } catch (const nlohmann::json::exception& e) {
    throw InputError(fmt::format("--reanalyse: {} is not JSON: {}", json.string(), e.what()));
  }
  const io::Table table = io::read_table(csv.string());
  auto column = [&](const std::string& name) -> const io::Column& {
    for (const io::Column& c : table.columns) {
      if (c.name == name) return c;
    }
    throw InputError(fmt::format("--reanalyse: {} has no column {}", csv.string(), name));
  };
  StudyResult result;
  for (std::size_t i = 0; i < table.rows(); ++i) {
    auto num = [&](const char* name) { return std::get<std::vector<double>>(column(name).values).at(i); };
    auto text = [&](const char* name) { return std::get<std::vector<std::string>>(column(name).values).at(i); };
    StudyRow r;
    r.spacing = num("spacing");
    r.c0_factor = num("c0_factor");
    r.density_scale = num("density_scale");
    r.e = num("e");
    r.outcome = text("outcome");
    r.peak_pressure = num("peak_pressure");
    r.peak_pressure_gap = num("peak_pressure_gap");
    r.closest_gap = num("closest_gap");
    r.particles = num("particles");
    r.steps = num("steps");
    r.wall_s = num("wall_s");
    r.folder = text("folder");
    const bool has_centre = std::any_of(table.columns.begin(), table.columns.end(),
                                        [](const io::Column& c) { return c.name == "peak_centre_pressure"; });
    r.peak_centre_pressure = has_centre ? num("peak_centre_pressure") : std::numeric_limits<double>::quiet_NaN();
    result.rows.push_back(r);
  }
  if (result.rows.empty()) throw InputError(fmt::format("--reanalyse: {} has no runs", csv.string()));
  StudyContext ctx;
  ctx.case_json = old.at("case");
  ctx.sph_json = old.at("sph");
  ctx.v0 = old.at("v0");
  ctx.St = old.at("St");
  ctx.glass_transition_pressure = ctx.case_json.at("model").at("glass_transition_pressure");
  ctx.film_thickness = ctx.case_json.at("liquid").at("film_thickness");
  const double radius = ctx.case_json.at("sphere").at("radius");
  ctx.zoom = std::min(ctx.sph_json.at("domain_radius").get<double>(), 8.0 * std::sqrt(radius * ctx.film_thickness));
  ctx.reference_by_run = old.value("reference_by_run", nlohmann::json::object());
  ctx.failures = old.value("failures", nlohmann::json::object());
  const StudyRow& first = result.rows.front();
  for (const StudyRow& r : result.rows) {
    if (r.c0_factor == first.c0_factor && r.density_scale == first.density_scale &&
        std::filesystem::exists(folder / r.folder / "frame_0.csv")) {
      ctx.frame_folders.push_back(r.folder);
    }
  }
  finish_study(folder, result, ctx);
  return result;
}

}  // namespace pendular::sph
