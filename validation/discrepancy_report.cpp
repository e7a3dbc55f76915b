#include "validation/discrepancy_report.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <functional>
#include <optional>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "pendular/errors.hpp"
#include "src/io/atomic_file.hpp"
#include "src/io/file_hash.hpp"
#include "src/io/gnuplot.hpp"
#include "src/io/metadata.hpp"

namespace pendular::validation {
namespace {

nlohmann::json optional_number(const std::optional<double>& x) { return x ? nlohmann::json(*x) : nlohmann::json(); }

/// Parameters in natural units: exp of the ln parameter, its standard error by the delta method.
nlohmann::json parameters_json(const ModelSummary& m) {
  nlohmann::json p = nlohmann::json::object();
  for (std::size_t k = 0; k < m.theta.size(); ++k) {
    std::string name = m.parameter_names[k];
    const bool offset = name.find("offset") != std::string::npos;
    if (!offset && name.rfind("ln ", 0) == 0) name = name.substr(3);
    // stderr null where the data do not see the parameter (not identified)
    const bool seen = std::isfinite(m.theta_se[k]);
    if (offset) {
      p[name] = {{"value", m.theta[k]},
                 {"stderr", seen ? nlohmann::json(m.theta_se[k]) : nlohmann::json()},
                 {"unit", "ln ratio to nominal"}};
    } else {
      const double v = std::exp(m.theta[k]);
      p[name] = {{"value", v}, {"stderr", seen ? nlohmann::json(v * m.theta_se[k]) : nlohmann::json()}};
    }
  }
  return p;
}

nlohmann::json model_json(const ModelSummary& m) {
  return {{"model", m.name},  {"parameters", parameters_json(m)}, {"chi2", m.chi2}, {"dof", m.dof},
          {"gof_p", m.gof_p}, {"gof_p_low", m.gof_p_low}};
}

void write_atomically(const std::filesystem::path& path, const std::string& text) {
  io::AtomicFile file(path);
  {
    std::ofstream out(file.temp());
    out << text;
    if (!out) throw InputError("--report: cannot write " + path.string());
  }
  file.commit();
}

/// e(St) per series: measured points, the baseline and the final model on a dense speed grid.
std::string write_plot(const std::filesystem::path& dir, const DataSet& data, const DiscrepancyResult& r,
                       const DiscrepancySettings& s) {
  const ModelSpec base = baseline_spec(s.baseline, data);
  std::optional<ModelSpec> named;
  if (!r.effects.empty()) {
    named = base;
    for (const std::string& id : r.effects) named = with_effect(*named, find_candidate(id));
  }
  std::string points =
                  "# measured points: series index, St, e, sigma, e_baseline and e_final at the point (fitted; for a "
                  "point near a stick the value that gives its quantile pull)\n",
              curves = "# model curves: series index, St, e_baseline, e_final\n";
  for (std::size_t i = 0; i < data.points.size(); ++i) {
    points += fmt::format("{},{:.8g},{:.8g},{:.6g},{:.8g},{}\n", data.series_of[i], r.St[i], data.points[i].e,
                          r.sigma[i], r.baseline.e_model[i],
                          named ? fmt::format("{:.8g}", r.final_model->e_model[i]) : std::string("NaN"));
  }
  for (std::size_t k = 0; k < data.series.size(); ++k) {
    const SeriesSpan sp = series_span(data, k);
    const std::size_t first = sp.first;
    const double vlo = sp.v0_min, vhi = sp.v0_max;
    const Case cb = point_case(data, first, base, r.baseline.theta);
    const Case cn = named ? point_case(data, first, *named, r.final_model->theta) : cb;
    for (int g = 0; g < 40; ++g) {
      const double v0 = 0.8 * vlo * std::pow(1.25 * vhi / (0.8 * vlo), g / 39.0);
      curves +=
          fmt::format("{},{:.8g},{:.8g},{}\n", k, stokes_number(data.points[first].collision, v0), restitution(cb, v0),
                      named ? fmt::format("{:.8g}", restitution(cn, v0)) : std::string("NaN"));
    }
  }
  write_atomically(dir / "points.csv", points);
  write_atomically(dir / "curves.csv", curves);
  const std::size_t S = data.series.size();
  const std::size_t cols = std::min<std::size_t>(S, 3), rows = (S + cols - 1) / cols;
  const std::string models = r.baseline.name + (named ? " and " + named->name() : std::string());
  // one multiplot page: per series its axes, then the plot command `layers(k)` gives
  auto page = [&](const std::string& output, const std::string& title, const std::string& axes,
                  const std::function<std::string(std::size_t)>& layers) {
    std::string text = fmt::format("set output '{}'\nset multiplot layout {},{} title {}\n", output, rows, cols,
                                   io::gnuplot_quoted(title));
    for (std::size_t k = 0; k < S; ++k) {
      text += fmt::format("set title {} noenhanced\nset xlabel 'St'\nset grid\n{}plot {}\n",
                          io::gnuplot_quoted(data.series[k]), axes, layers(k));
    }
    return text + "unset multiplot\n";
  };
  auto named_layer = [&](std::size_t k, const std::string& file, const std::string& columns, const std::string& style) {
    return named ? fmt::format(", '{}' using ($1=={}?$2:1/0):{} {} lc rgb '#d62728' title '+ {}'", file, k, columns,
                               style, fmt::join(r.effects, " + "))
                 : std::string();
  };
  std::string gp =
      fmt::format("set terminal pngcairo size {},{} font ',9'\nset datafile separator ','\n", 380 * cols, 300 * rows);
  gp += page("e_st.png", "e(St) per series: " + models, "set ylabel 'e'\nset key bottom right\n", [&](std::size_t k) {
    return fmt::format(
               "'points.csv' using ($1=={0}?$2:1/0):3:4 with yerrorbars pt 7 ps 0.6 lc rgb 'black' title "
               "'measured', 'curves.csv' using ($1=={0}?$2:1/0):3 with lines lw 2 lc rgb '#1f77b4' title "
               "'baseline'",
               k) +
           named_layer(k, "curves.csv", "4", "with lines lw 2 dt 2");
  });
  // the residuals in sigma of each point: where the small effects show
  gp += page("residuals.png", "(e - model) / sigma per series: " + models,
             "set ylabel '(e - model) / sigma'\nset key below\n", [&](std::size_t k) {
               return fmt::format(
                          "'points.csv' using ($1=={}?$2:1/0):(($3-$5)/$4) with points pt 7 ps 0.8 lc rgb "
                          "'#1f77b4' title 'baseline'",
                          k) +
                      named_layer(k, "points.csv", "(($3-$6)/$4)", "with points pt 9 ps 0.9") +
                      ", 2 with lines dt 3 lc rgb 'gray' notitle, -2 with lines dt 3 lc rgb 'gray' notitle";
             });
  write_atomically(dir / "e_st.gp", gp);
  if (!io::run_gnuplot(dir, "e_st.gp")) {
    return io::gnuplot_installed() ? "(gnuplot failed on e_st.gp)" : "(gnuplot is not installed: run e_st.gp later)";
  }
  return "![e(St) per series, before and after](e_st.png)\n\n![residuals in sigma per series, before and "
         "after](residuals.png)";
}

/// Section 1. the data and the noise model.
std::string data_section(const DataSet& data, const nlohmann::json& j) {
  std::string md;
  md += fmt::format(
      "\n## 1. Data and noise model\n\n{} points in {} series from `{}` (SHA-256 `{}`).\n"
      "Point errors: e_sigma and v0_sigma with the covariance of e = v_f / v0; per-series offsets of ln mu "
      "(prior sd {}) and ln h0 (prior sd {}) fitted with the rest.\n",
      data.points.size(), data.series.size(), j["provenance"]["data"].get<std::string>(),
      j["provenance"]["data_sha256"].get<std::string>(), j["provenance"]["settings"]["viscosity_offset"].dump(),
      j["provenance"]["settings"]["film_offset"].dump());
  int near = 0;
  for (const auto& p : j["points"]) near += p["near_stick"].get<bool>() ? 1 : 0;
  if (near > 0) {
    md += fmt::format(
        "{} point{} near a stick (the speeds within 3 v0_sigma straddle the baseline's St_c): for every model {} "
        "pull is the quantile of the measured e under the model's predictive distribution over the true speed "
        "(12-node Gauss-Hermite; an e of exactly 0 censored), and {} e_baseline and e_final are the values that "
        "give that pull (e - sigma q), not e at the measured v0.\n",
        near, near == 1 ? " lies" : "s lie", near == 1 ? "its" : "their", near == 1 ? "its" : "their");
  }
  return md;
}

/// Section 2. the baseline fit.
std::string baseline_section(const DiscrepancyResult& r, const nlohmann::json& j) {
  std::string md;
  md += fmt::format(
      "\n## 2. Baseline fit: {}\n\nchi2 = {:.2f} on {} dof (p = {:.3g}).\n\n| parameter | value | stderr "
      "|\n|---|---|---|\n",
      r.baseline.name, r.baseline.chi2, r.baseline.dof, r.baseline.gof_p);
  for (const auto& [name, v] : j["baseline"]["parameters"].items()) {
    md += fmt::format(
        "| {} | {:.5g} | {} |\n", name, v["value"].get<double>(),
        v["stderr"].is_null() ? std::string("not identified") : fmt::format("{:.2g}", v["stderr"].get<double>()));
  }
  return md;
}

/// Section 3. detection: threshold, screen statistics, what each candidate does.
std::string detection_section(const DiscrepancyResult& r) {
  std::string md;
  md += fmt::format(
      "\n## 3. Detection\n\nFamily-wise threshold on the screen statistic (linearised chi2 gain, max over "
      "strengths and candidates) at alpha = {:.3g}: **{:.2f}**; largest: {:.2f}. Baseline goodness of fit "
      "tested at {:.3g}. Discrepancy: **{}**.\n\n",
      r.alpha_screen, r.threshold, r.max_statistic, r.alpha_gof,
      r.discrepancy          ? "yes"
      : r.screen_unconfirmed ? "no (the linearised screen passed, but no refit confirmed it: section 4)"
                             : "no");
  md +=
      "| candidate | screen stat | at strength | noncentrality | identifiability | passes | LOSO gap (lin.) "
      "|\n|---|---|---|---|---|---|---|\n";
  for (const auto& c : r.candidates) {
    md += fmt::format("| {} | {:.2f} | {:.3g} | {:.2f} | {:.2f} | {} | {:.3f} |\n", c.id, c.screen_statistic,
                      c.screen_strength, c.noncentrality, c.identifiability, c.passes ? "yes" : "no", c.cv_gap_linear);
  }
  md += "\nWhat each candidate does to e(St):\n\n";
  for (const auto& c : r.candidates) {
    const Candidate& cat = find_candidate(c.id);
    md += fmt::format("- `{}` ({} [{}], plausible {:g}-{:g}): {}\n", c.id, cat.strength, cat.unit, cat.plausible_lo,
                      cat.plausible_hi, cat.signature);
  }
  return md;
}

/// Section 4. the refits, the confusion matrix and the separating measurement.
std::string refits_section(const DiscrepancyResult& r) {
  std::string md;
  md +=
      "\n## 4. Refits (those that pass, which decide; the others too when none of them is viable)\n\n"
      "| candidate | passes | strength | stderr | chi2 gain | AIC | BIC | GOF p | plausible | viable |\n"
      "|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& c : r.candidates) {
    if (!c.refitted) continue;
    md += fmt::format("| {} | {} | {:.4g} | {} | {:.2f} | {:.2f} | {:.2f} | {:.3g} | {} | {} |\n", c.id,
                      c.passes ? "yes" : "no", c.strength,
                      c.identified ? fmt::format("{:.2g}", c.strength_se) : std::string("not identified"), c.delta_chi2,
                      c.aic, c.bic, c.gof_p, c.plausible ? "yes" : "no", c.viable ? "yes" : "no");
  }
  md += fmt::format(
      "\nConfusion (cosine of the projected signatures where |P d| ~ 4, a 4-sigma effect; |C| > {}: this "
      "design tells them apart only when the effect is strong):\n\n|   |",
      confusable_correlation);
  for (const auto& c : r.candidates) md += " " + c.id + " |";
  md += "\n|---|";
  for (std::size_t k = 0; k < r.candidates.size(); ++k) md += "---|";
  md += "\n";
  for (std::size_t a = 0; a < r.candidates.size(); ++a) {
    md += "| " + r.candidates[a].id + " |";
    for (std::size_t b = 0; b < r.candidates.size(); ++b) md += fmt::format(" {:.2f} |", r.confusion[a][b]);
    md += "\n";
  }
  if (r.separating) {
    const auto& m = *r.separating;
    md += fmt::format(
        "\n**Separating measurement**: series {} spheres with nominal mu = {:.4g} Pa s, h0 = {:.4g} m (each model adds "
        "its own offsets for the series) at v0 = {:.4g} m/s: "
        "e = {:.4f} under {} against {:.4f} under {}, {:.1f} sigma of one collision apart.\n",
        m.series, m.viscosity, m.film_thickness, m.v0, m.e_first, m.first, m.e_second, m.second, m.separation);
  }
  return md;
}

/// Section 5. the gaps on held-out series and the final model.
/// Section 4b. the named model's residuals screened for a second effect.
std::string second_look_section(const DiscrepancyResult& r) {
  if (!r.second_look) return {};
  const DiscrepancyResult::SecondLook& s = *r.second_look;
  std::string md = fmt::format(
      "\n## 4b. A second effect? (the residuals of {} screened again; threshold {:.2f}, largest statistic "
      "{:.2f})\n\n| candidate | screen statistic | passes | pair's chi2 gain over {} | strength | GOF p | viable |\n"
      "|---|---|---|---|---|---|---|\n",
      s.after, s.threshold, s.max_statistic, s.after);
  for (const CandidateScore& c : s.candidates) {
    md += fmt::format("| {} | {:.2f} | {} | {} | {} | {} | {} |\n", c.id, c.screen_statistic, c.passes ? "yes" : "no",
                      c.refitted ? fmt::format("{:.2f}", c.delta_chi2) : "—",
                      c.refitted ? fmt::format("{:.4g}", c.strength) : "—",
                      c.refitted ? fmt::format("{:.3g}", c.gof_p) : "—", c.refitted && c.viable ? "yes" : "no");
  }
  if (r.gap_after_first) {
    md += fmt::format("\nHeld-out gap in two steps: {:.3f} (baseline) -> {:.3f} (+ {}) -> {} (+ both).\n", r.gap_before,
                      *r.gap_after_first, s.after, r.gap_after ? fmt::format("{:.3f}", *r.gap_after) : "—");
  }
  return md;
}

std::string gaps_section(const DataSet& data, const DiscrepancyResult& r, const nlohmann::json& j) {
  std::string md;
  md += fmt::format(
      "\n## 5. Gap on held-out series (leave-one-series-out refits; 1 = the noise)\n\n"
      "- before (baseline): **{:.3f}**\n- after (+ named effect): **{}**\n- with a smooth correction (baseline + "
      "a Gaussian-process correction learnt from the other series; a yardstick, not a floor): {}\n- closure "
      "(before - after) / (before - 1), the share of the gap above the noise that the effect closes: {}\n{}\n"
      "| series | before | after |\n|---|---|---|\n",
      r.gap_before, r.gap_after ? fmt::format("{:.3f}", *r.gap_after) : "—",
      r.gap_gp ? fmt::format("{:.3f}", *r.gap_gp) : "—",
      j["closure"].is_null() ? "—" : fmt::format("{:.2f}", j["closure"].get<double>()),
      r.gap_in_sample ? "\nOne series: nothing to hold out, so these gaps are in-sample.\n" : "");
  for (std::size_t k = 0; k < data.series.size(); ++k) {
    md += fmt::format("| {} | {:.3f} | {} |\n", data.series[k], r.gap_before_series[k],
                      r.gap_after_series.empty() ? "—" : fmt::format("{:.3f}", r.gap_after_series[k]));
  }
  if (r.final_model) {
    md += fmt::format("\nFinal model {}: chi2 = {:.2f} on {} dof (p = {:.3g}).\n", r.final_model->name,
                      r.final_model->chi2, r.final_model->dof, r.final_model->gof_p);
  }
  return md;
}

std::string markdown(const DataSet& data, const DiscrepancyResult& r, const nlohmann::json& j,
                     const std::string& plot) {
  std::string md = "# Discrepancy report (pendular discrepancy)\n\n";
  std::string named;
  for (const std::string& id : r.effects) named += (named.empty() ? " — `" : " + `") + id + "`";
  md += fmt::format("**Decision: {}**{}\n\n", to_string(r.decision), named);
  for (const auto& line : r.reasons) md += "- " + line + "\n";
  for (const auto& line : r.notes) md += "- note: " + line + "\n";
  md += data_section(data, j) + baseline_section(r, j) + detection_section(r) + refits_section(r) +
        second_look_section(r) + gaps_section(data, r, j);
  md += "\n" + plot + "\n\n## 6. How it was made\n\n```json\n" + j["provenance"].dump(2) + "\n```\n";
  return md;
}

/// The candidates' scores, catalogue entries and refits.
nlohmann::json candidates_json(const std::vector<CandidateScore>& scores) {
  nlohmann::json candidates = nlohmann::json::array();
  for (const auto& c : scores) {
    const Candidate& cat = find_candidate(c.id);
    nlohmann::json j = {{"id", c.id},
                        {"strength_symbol", cat.strength},
                        {"unit", cat.unit},
                        {"signature", cat.signature},
                        {"plausible_range", {cat.plausible_lo, cat.plausible_hi}},
                        {"screen_statistic", c.screen_statistic},
                        {"screen_strength", c.screen_strength},
                        {"noncentrality", c.noncentrality},
                        {"identifiability", c.identifiability},
                        {"passes", c.passes},
                        {"cv_gap_linearised", c.cv_gap_linear},
                        {"refitted", c.refitted}};
    if (!c.refit_error.empty()) j["refit_error"] = c.refit_error;
    if (c.refitted) {
      j["strength"] = c.strength;
      j["strength_stderr"] = c.identified ? nlohmann::json(c.strength_se) : nlohmann::json();
      j["identified"] = c.identified;
      j["delta_chi2"] = c.delta_chi2;
      j["chi2"] = c.chi2;
      j["aic"] = c.aic;
      j["bic"] = c.bic;
      j["gof_p"] = c.gof_p;
      j["plausible"] = c.plausible;
      j["viable"] = c.viable;
    }
    candidates.push_back(j);
  }
  return candidates;
}

/// Step 4b (null when no effect was named or fitted): the screen of its residuals and the pairs.
nlohmann::json second_look_json(const DiscrepancyResult& r) {
  if (!r.second_look) return nullptr;
  const DiscrepancyResult::SecondLook& s = *r.second_look;
  return {{"after", s.after},
          {"threshold", s.threshold},
          {"max_statistic", s.max_statistic},
          {"candidates", candidates_json(s.candidates)}};
}

/// The measurement that would separate two ambiguous candidates (null when there is none).
nlohmann::json separating_json(const DiscrepancyResult& r) {
  nlohmann::json separating;
  if (r.separating) {
    const auto& m = *r.separating;
    separating = {{"series", m.series},
                  {"v0", m.v0},
                  {"viscosity", m.viscosity},
                  {"film_thickness", m.film_thickness},
                  {"e", {{m.first, m.e_first}, {m.second, m.e_second}}},
                  {"separation_sigma", m.separation}};
  }
  return separating;
}

/// The gap before and after, per series.
nlohmann::json gap_per_series_json(const DataSet& data, const DiscrepancyResult& r) {
  nlohmann::json per_series = nlohmann::json::object();
  for (std::size_t k = 0; k < data.series.size(); ++k) {
    per_series[data.series[k]] = {
        {"before", r.gap_before_series[k]},
        {"after", r.gap_after_series.empty() ? nlohmann::json() : nlohmann::json(r.gap_after_series[k])}};
  }
  return per_series;
}

/// Each point with its St, sigma and the two models' e.
nlohmann::json points_json(const DataSet& data, const DiscrepancyResult& r) {
  nlohmann::json points = nlohmann::json::array();
  for (std::size_t i = 0; i < data.points.size(); ++i) {
    const auto& m = data.points[i];
    points.push_back({{"series", m.series},
                      {"v0", m.v0},
                      {"St", r.St[i]},
                      {"e", m.e},
                      {"sigma", r.sigma[i]},
                      {"near_stick", i < r.near_stick.size() && r.near_stick[i]},
                      {"e_baseline", r.baseline.e_model[i]},
                      {"e_final", r.final_model ? nlohmann::json(r.final_model->e_model[i]) : nlohmann::json()}});
  }
  return points;
}

/// (before - after) / (before - 1): the share of the gap above the noise (1) the named effect
/// closes, where there is a gap after and the baseline's is above the noise.
std::optional<double> closure_of(const DiscrepancyResult& r) {
  std::optional<double> closure;
  if (r.gap_after && r.gap_before > 1.0) closure = (r.gap_before - *r.gap_after) / (r.gap_before - 1.0);
  return closure;
}

/// What the result was made from: the data file, the settings, the seed and the build.
nlohmann::json provenance_json(const DataSet& data, const DiscrepancySettings& s, const std::string& data_path) {
  std::vector<std::string> effect_ids;
  for (const Candidate* c : s.candidates) effect_ids.push_back(c->id);
  return {{"data", std::filesystem::path(data_path).filename().string()},
          {"data_sha256", io::sha256_of_file(data_path)},
          {"points", data.points.size()},
          {"series", data.series},
          {"settings",
           {{"baseline", to_string(s.baseline)},
            {"effects", effect_ids},
            {"viscosity_offset", s.noise.viscosity_offset},
            {"film_offset", s.noise.film_offset},
            {"alpha", s.alpha},
            {"gof_share", s.gof_share},
            {"gof_level", s.gof_level},
            {"margin", s.margin},
            {"grid", s.grid},
            {"draws", s.draws},
            {"rtol", s.rtol},
            {"gp_correction", s.gp_correction}}},
          {"seeds", {{"threshold_monte_carlo", s.seed}}},
          {"build", io::build_metadata()}};
}

}  // namespace

nlohmann::json discrepancy_json(const DataSet& data, const DiscrepancyResult& r, const DiscrepancySettings& s,
                                const std::string& data_path) {
  std::vector<std::string> ids;
  for (const auto& c : r.candidates) ids.push_back(c.id);
  return {{"decision", to_string(r.decision)},
          {"effect", r.effect ? nlohmann::json(*r.effect) : nlohmann::json()},
          {"effects", r.effects},
          {"remaining_discrepancy", r.discrepancy && (!r.effect || r.remaining_discrepancy)},
          {"screen_unconfirmed", r.screen_unconfirmed},
          {"ambiguous", r.ambiguous_set},
          {"reasons", r.reasons},
          {"notes", r.notes},
          {"discrepancy", r.discrepancy},
          {"threshold", r.threshold},
          {"max_statistic", r.max_statistic},
          {"alpha", s.alpha},
          {"alpha_screen", r.alpha_screen},
          {"alpha_gof", r.alpha_gof},
          {"baseline", model_json(r.baseline)},
          {"fitted", model_json(r.final_model ? *r.final_model : r.baseline)},
          {"candidates", candidates_json(r.candidates)},
          {"second_look", second_look_json(r)},
          {"confusion", {{"ids", ids}, {"matrix", r.confusion}}},
          {"separating_measurement", separating_json(r)},
          {"gap_before", r.gap_before},
          {"gap_after", optional_number(r.gap_after)},
          {"gap_after_first", optional_number(r.gap_after_first)},
          {"gap_gp", optional_number(r.gap_gp)},
          {"gap_in_sample", r.gap_in_sample},
          {"gap_before_linearised", r.gap_before_linear},
          {"closure", optional_number(closure_of(r))},
          {"gap_per_series", gap_per_series_json(data, r)},
          {"points", points_json(data, r)},
          {"provenance", provenance_json(data, s, data_path)}};
}

void write_discrepancy_report(const std::filesystem::path& folder, const DataSet& data, const DiscrepancyResult& r,
                              const DiscrepancySettings& s, const nlohmann::json& j) {
  std::filesystem::create_directories(folder);
  const std::string plot = write_plot(folder, data, r, s);
  write_atomically(folder / "report.json", j.dump(2) + "\n");
  write_atomically(folder / "report.md", markdown(data, r, j, plot));
}

}  // namespace pendular::validation
