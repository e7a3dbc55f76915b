#include "validation/validation_report.hpp"

#include <cmath>
#include <fstream>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "reference/closed_form.hpp"
#include "reference/reference_solver.hpp"
#include "pendular/errors.hpp"
#include "src/gsl_raii.hpp"
#include "src/io/atomic_file.hpp"
#include "src/io/gnuplot.hpp"
#include "src/io/metadata.hpp"
#include "src/kernels/min_separation.hpp"
#include "src/presets.hpp"
#include "sweep/critical.hpp"
#include "validation/fit_plot.hpp"
#include "validation/fitting.hpp"
#include "validation/measured_data.hpp"

namespace pendular::validation {
namespace {

/// The critical Stokes numbers the seed reads off its Fig. 11 (section IV.B), per preset.
struct StatedCritical {
  const char* preset;
  double St_c;
};
const StatedCritical stated_critical[] = {
    {"stainless-steel-smooth", 2.5}, {"chrome-steel-smooth", 2.5}, {"stainless-steel-14um", 4.0},
    {"stainless-steel-32.5um", 4.0}, {"chrome-steel-14um", 4.0},   {"chrome-steel-32.5um", 4.0},
    {"alumina-smooth", 4.0},         {"alumina-44um", 5.0},        {"alumina-57um", 5.0},
};

Case with_criterion(Case c, MinSeparation m, double P = 9e6) {
  c.model.min_separation = m;
  c.model.glass_transition_pressure = P;
  return c;
}

/// The parameter for which the model's St_c equals a stated one (GSL Brent in log space).
double parameter_for_critical(const Case& base, FitParameter p, double St_c) {
  auto St_c_at = [&](double log_value) {
    Case c = base;
    if (p == FitParameter::glass_transition_pressure) {
      c = with_criterion(c, MinSeparation::glass_transition, std::exp(log_value));
    } else {
      c = with_criterion(c, MinSeparation::constant);
      c.model.roughness = std::exp(log_value);
    }
    try {
      return find_critical(c, SolverKind::closed_form, 1e-12).St_c - St_c;
    } catch (const InputError&) {  // no St_c: rebounds everywhere (film never acts) or never
      return solve_closed_form(c, impact_speed(c, St_c)).rebound ? -St_c : 1e9;
    }
  };
  const double lo = p == FitParameter::glass_transition_pressure ? std::log(1e4) : std::log(1e-9);
  const double hi =
      p == FitParameter::glass_transition_pressure ? std::log(1e11) : std::log(0.999 * base.liquid.film_thickness);
  if (St_c_at(lo) * St_c_at(hi) > 0) return std::nan("");
  return std::exp(gsl::brent_root(St_c_at, lo, hi, 1e-10, 0.0, "parameter for a stated St_c"));
}

/// The report as it grows: the markdown text and the JSON beside it.
struct Report {
  std::string md;
  nlohmann::json json;
};

void introduction(Report& r, const std::string& data) {
  r.json["build"] = io::build_metadata();
  r.json["data"] = data;
  r.md += "# Validation report: the seed's stated measurements against pendular\n\n";
  r.md += fmt::format(
      "Made by `pendular validate` ({} {}), reference solver at rtol = {:g}, from `{}` and the\n"
      "stated values of `validation/data/seed_stated_values.csv`. The seed reports most of its data as\n"
      "figures only; these are the numbers it states in its text.\n\n",
      r.json["build"]["version"].get<std::string>(), r.json["build"]["git_revision"].get<std::string>(),
      SolverSettings{}.rtol, data);
}

/// 1. measured e against the model with the seed's parameters
void measured_points(Report& r, const std::vector<Measurement>& points) {
  r.md +=
      "## 1. Measured restitution against the model\n\n"
      "| series | v0 [m/s] | St | e measured | e, glass transition 9 MPa | e, constant h_min = Ra |\n"
      "|---|---|---|---|---|---|\n";
  r.json["points"] = nlohmann::json::array();
  for (const auto& m : points) {
    const double e_gt = solve_reference(with_criterion(m.collision, MinSeparation::glass_transition), m.v0).e;
    const double e_const = solve_reference(with_criterion(m.collision, MinSeparation::constant), m.v0).e;
    const double St = stokes_number(m.collision, m.v0);
    r.md += fmt::format("| {} | {:.3f} ± {:.3f} | {:.3f} | {:.3f} | {:.4f} | {:.4f} |\n", m.series, m.v0, m.v0_sigma,
                        St, m.e, e_gt, e_const);
    r.json["points"].push_back({{"series", m.series},
                                {"v0", m.v0},
                                {"St", St},
                                {"e", m.e},
                                {"e_glass_transition_9MPa", e_gt},
                                {"e_constant_roughness", e_const}});
  }
  r.md +=
      "\nThe smooth-steel point is matched by the glass-transition criterion at the seed's P_gt = 9 MPa;\n"
      "a constant h_min equal to the (sub-micron) roughness makes the smooth spheres stick. For the\n"
      "32.5 µm spheres both criteria rebound; which is closer is in the table.\n\n";
}

/// 2. critical Stokes numbers, and the parameter each criterion needs to meet the stated one
void critical_numbers(Report& r) {
  r.md +=
      "## 2. Critical Stokes numbers\n\n"
      "The seed reads St_c off its Fig. 11 (section IV.B) to about half a unit.\n\n"
      "| preset | stated St_c (read off) | model, glass transition 9 MPa | model, constant h_min = Ra | "
      "P_gt that gives the stated St_c [MPa] | h_min that gives it [µm] |\n|---|---|---|---|---|---|\n";
  r.json["critical"] = nlohmann::json::array();
  for (const StatedCritical& s : stated_critical) {
    const Case& c = preset(s.preset);
    const double gt = find_critical(with_criterion(c, MinSeparation::glass_transition), SolverKind::reference).St_c;
    const double cst = find_critical(with_criterion(c, MinSeparation::constant), SolverKind::reference).St_c;
    const double P = parameter_for_critical(c, FitParameter::glass_transition_pressure, s.St_c);
    const double h = parameter_for_critical(c, FitParameter::roughness, s.St_c);
    r.md += fmt::format("| {} | {:.1f} | {:.3f} | {:.3f} | {:.3g} | {:.3g} |\n", s.preset, s.St_c, gt, cst, P / 1e6,
                        h * 1e6);
    r.json["critical"].push_back({{"preset", s.preset},
                                  {"stated", s.St_c},
                                  {"glass_transition_9MPa", gt},
                                  {"constant_roughness", cst},
                                  {"P_gt_for_stated", P},
                                  {"h_min_for_stated", h}});
  }
}

/// 3. both parameters fitted to each measured point; a failed fit is said in the report
void fitted_parameters(Report& r, const std::vector<Measurement>& points) {
  r.md +=
      "\n## 3. Parameters fitted to the measured points\n\n"
      "GSL `multifit_nlinear`, weighted by the error that the stated 5 % St error causes through the slope\n"
      "of e(St) (no e error is stated). With one point per series the fit is exact (dof = 0), so the\n"
      "standard error comes from the v0 uncertainty alone.\n\n"
      "| series | parameter | fitted | standard error |\n|---|---|---|---|\n";
  r.json["fits"] = nlohmann::json::array();
  for (const auto& m : points) {
    for (auto p : {FitParameter::glass_transition_pressure, FitParameter::roughness}) {
      try {
        const auto f = fit_parameter({m}, p);
        const bool pressure = p == FitParameter::glass_transition_pressure;
        r.md += fmt::format("| {} | {} | {:.4g} {} | {:.2g} {} |\n", m.series, to_string(p),
                            pressure ? f.value / 1e6 : f.value * 1e6, pressure ? "MPa" : "µm",
                            pressure ? f.stderr_value / 1e6 : f.stderr_value * 1e6, pressure ? "MPa" : "µm");
        r.json["fits"].push_back(
            {{"series", m.series}, {"param", to_string(p)}, {"value", f.value}, {"stderr", f.stderr_value}});
      } catch (const std::runtime_error& e) {  // NumericalError or InputError: say so in the report
        r.md += fmt::format("| {} | {} | no fit: {} | |\n", m.series, to_string(p), e.what());
      }
    }
  }
}

/// The measured points over the model fitted per series (P_gt).
void fit_plot(Report& r, const std::filesystem::path& folder, const std::vector<Measurement>& points) {
  try {
    std::vector<FitResult> fits;
    for (const auto& m : points) {
      auto f = fit_parameter({m}, FitParameter::glass_transition_pressure);
      f.series = m.series;
      fits.push_back(f);
    }
    write_fit_plot(folder, points, fits);
    r.md += "\n![measured points over the fitted glass-transition model](fit.png)\n";
  } catch (const std::runtime_error& e) {
    r.md += fmt::format("\n(no fit plot: {})\n", e.what());
  }
}

/// 4. the seed's Fig. 3: its data, script and plot
void fig3(Report& r, const std::filesystem::path& folder) {
  {
    std::ofstream fig(folder / "fig3_hgt.csv");
    fig << "# seed Fig. 3: h_gt = sqrt(3 mu r* v / P_gt) at v = v0(St), P_gt = 400 MPa\n# St, chrome steel (3 Pa s) "
           "[m], alumina (1 Pa s) [m]\n";
    const Case& cs = preset("chrome-steel-smooth");
    const Case& al = preset("alumina-smooth");
    for (int k = 1; k <= 200; ++k) {
      const double St = 20.0 * k / 200.0;
      auto hgt = [&](const Case& c) {
        return kernels::glass_transition_gap(c.liquid.viscosity, reduced_radius(c), impact_speed(c, St), 4e8);
      };
      fig << fmt::format("{:.6g},{:.8g},{:.8g}\n", St, hgt(cs), hgt(al));
    }
    std::ofstream gp(folder / "fig3_hgt.gp");
    gp << "set terminal pngcairo size 700,480 font ',10'\nset output 'fig3_hgt.png'\nset datafile separator ','\n"
       << "set xlabel 'St'\nset ylabel 'h_{gt} [µm]'\nset grid\nset key top left\n"
       << "set title 'seed Fig. 3: glass-transition length at P_{gt} = 400 MPa'\n"
       << "plot 'fig3_hgt.csv' using 1:($2*1e6) with lines lw 2 title 'chrome steel, 3 Pa s', "
       << "'' using 1:($3*1e6) with lines lw 2 title 'alumina, 1 Pa s'\n";
  }
  io::run_gnuplot(folder, "fig3_hgt.gp");
  const double h20_cs =
      kernels::glass_transition_gap(3.0, 12.7e-3 / 2, impact_speed(preset("chrome-steel-smooth"), 20.0), 4e8);
  const double h20_al =
      kernels::glass_transition_gap(1.0, 12.7e-3 / 2, impact_speed(preset("alumina-smooth"), 20.0), 4e8);
  r.md += fmt::format(
      "\n## 4. The seed's Fig. 3, regenerated\n\n![Fig. 3](fig3_hgt.png)\n\n"
      "At St = 20, h_gt = {:.1f} µm for chrome steel and {:.1f} µm for alumina (the seed: roughness must "
      "exceed about 15 and 5 µm for it to dominate).\n\n",
      h20_cs * 1e6, h20_al * 1e6);
}

/// 5. what it says about the conclusion, from the numbers of sections 1-3
void conclusion(Report& r) {
  const nlohmann::json& json = r.json;
  const auto& first = json["points"][0];
  const auto& second = json["points"][1];
  r.md += "## 5. What these numbers say about the seed's conclusion\n\n";
  double smooth_h_min = std::nan(""), smooth_P = std::nan("");
  for (const auto& f : json["fits"]) {
    if (f["series"] != first["series"]) continue;
    (f["param"] == "roughness" ? smooth_h_min : smooth_P) = f["value"].get<double>();
  }
  r.md += fmt::format(
      "- Smooth spheres: the glass-transition criterion at 9 MPa gives e = {:.3f} against the measured 0.41 at\n"
      "  v0 = 0.205 m/s (the fit gives P_gt = {:.1f} MPa) and St_c = {:.2f} against the read-off 2.5; a constant\n"
      "  h_min equal to the roughness (1 µm) gives e = {:.3f} and St_c = {:.1f}. A constant h_min reproduces the\n"
      "  smooth point only at {:.0f} µm, {:.0f} times the roughness, as the seed says (section IV.C).\n",
      first["e_glass_transition_9MPa"].get<double>(), smooth_P / 1e6,
      json["critical"][0]["glass_transition_9MPa"].get<double>(), first["e_constant_roughness"].get<double>(),
      json["critical"][0]["constant_roughness"].get<double>(), smooth_h_min * 1e6, smooth_h_min / 1e-6);
  {
    const double e_meas = second["e"].get<double>();
    const double e_gt = second["e_glass_transition_9MPa"].get<double>();
    const double e_cst = second["e_constant_roughness"].get<double>();
    const bool constant_closer = std::abs(e_cst - e_meas) < std::abs(e_gt - e_meas);
    r.md += fmt::format(
        "- Rough spheres (32.5 µm): the measured {:.3f} at v0 = {:.3f} m/s is {} the glass-transition prediction\n"
        "  ({:.3f}) and {} the constant-h_min prediction ({:.3f}); the constant criterion is {} closer. Table 3 gives\n"
        "  the parameter each criterion needs to meet it. One point with no stated e error cannot separate the\n"
        "  criteria: the seed's conclusion for rough spheres rests on its Fig. 11-12 data, which the text does not\n"
        "  give, and on e_dry = 0.66 here against 0.65 in Table I.\n",
        e_meas, second["v0"].get<double>(), e_meas < e_gt ? "below" : "above", e_gt, e_meas < e_cst ? "below" : "above",
        e_cst, constant_closer ? "the" : "not the");
  }
  r.md +=
      "- The read-off critical Stokes numbers (table 2) are stated only to about ±0.5; the P_gt and h_min that\n"
      "  reproduce them show how much each criterion must be tuned per roughness class. They are consistent with\n"
      "  a glass transition for smooth spheres and a roughness-set h_min of the order of the asperity size for rough\n"
      "  ones, but with these few numbers the evidence is qualitative, not a fit with error bars.\n";
}

}  // namespace

void write_validation_report(const std::filesystem::path& folder, const std::string& data_file) {
  const auto points = read_measurements(data_file);
  io::make_output_folder(folder);
  Report report;
  introduction(report, data_file);
  measured_points(report, points);
  critical_numbers(report);
  fitted_parameters(report, points);
  fit_plot(report, folder, points);
  fig3(report, folder);
  conclusion(report);
  std::ofstream out(folder / "report.md");
  out << report.md;
  std::ofstream j(folder / "report.json");
  j << report.json.dump(2) << '\n';
}

}  // namespace pendular::validation
