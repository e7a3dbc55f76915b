#include "validation/fit_plot.hpp"

#include <cmath>
#include <fstream>
#include <map>
#include <string>

#include <fmt/format.h>

#include "src/io/atomic_file.hpp"
#include "src/io/csv.hpp"
#include "src/io/gnuplot.hpp"

namespace pendular::validation {
namespace {

/// The measured points of every fit and the model e(St) per series at its fitted value.
void write_fit_data(const std::filesystem::path& folder, const std::vector<Measurement>& points,
                    const std::vector<FitResult>& fits) {
  std::ofstream pts(folder / "fit_points.csv");
  pts << "# measured points: St, e, e error bar (one sigma, e_sigma and v0_sigma through the slope), series\n";
  for (const auto& f : fits) {
    for (std::size_t i = 0; i < f.St.size(); ++i) {
      pts << fmt::format("{:.10g},{:.10g},{:.10g},{}\n", f.St[i], f.e_measured[i], f.sigma[i],
                         io::csv_field(f.point_series[i]));
    }
  }
  std::ofstream curves(folder / "fit_curves.csv");
  curves << "# model e(St) per series at the fitted value; blank lines separate the series\n";
  std::map<std::string, const Measurement*> first_row;
  for (const auto& m : points) first_row.emplace(m.series, &m);
  for (const auto& [series, m] : first_row) {
    double value = fits.front().value;
    for (const auto& f : fits) {
      if (f.series == series) value = f.value;
    }
    curves << "# " << io::one_line(series) << "\n";
    for (int k = 0; k <= 200; ++k) {
      const double St = 0.5 + 19.5 * k / 200.0;
      Measurement probe = *m;
      probe.v0 = impact_speed(m->collision, St);
      curves << fmt::format("{:.8g},{:.10g}\n", St, model_restitution(probe, fits.front().param, value));
    }
    curves << "\n\n";
  }
}

/// "P_gt = 9.12 ± 0.31 MPa, χ²/dof = 1.1": a fit's value and standard error in the unit it is read in.
std::string fitted_text(const FitResult& f) {
  const bool pressure = f.param == FitParameter::glass_transition_pressure;
  const double scale = pressure ? 1e-6 : 1e6;
  std::string t = fmt::format("{} = {:.4g} ± {:.2g} {}", pressure ? "P_gt" : "h_min", f.value * scale,
                              f.stderr_value * scale, pressure ? "MPa" : "µm");
  if (!std::isnan(f.chi2_dof)) t += fmt::format(", χ²/dof = {:.3g}", f.chi2_dof);
  return t;
}

void write_fit_script(const std::filesystem::path& folder, const std::vector<Measurement>& points,
                      const std::vector<FitResult>& fits) {
  std::map<std::string, int> names;  // the order of fit_curves.csv's blocks
  for (const auto& m : points) names.emplace(m.series, 0);
  const bool per_series = fits.size() > 1 || fits.front().series != "all";
  std::string curves;
  int index = 0;
  for (const auto& [name, unused] : names) {
    std::string title = name;
    for (const auto& f : fits) {
      if (per_series && f.series == name) title += ": " + fitted_text(f);
    }
    curves += fmt::format("'fit_curves.csv' index {} using 1:2 with lines lw 2 title {} noenhanced, ", index++,
                          io::gnuplot_quoted(title));
  }
  const std::string title =
      per_series ? "measured e(St) and the model fitted per series (" + to_string(fits.front().param) + ")"
                 : "measured e(St) and the fitted model: " + fitted_text(fits.front());
  std::ofstream gp(folder / "fit.gp");
  gp << "set terminal pngcairo size 800,560 font ',10'\nset encoding utf8\nset output 'fit.png'\n"
     << "set datafile separator ','\n"
     << "set xlabel 'St'\nset ylabel 'e'\nset xrange [0:20]\nset yrange [0:1]\nset key bottom right\nset grid\n"
     << "set title " << io::gnuplot_quoted(title) << " noenhanced\n"
     << "plot " << curves << "'fit_points.csv' using 1:2:3 with yerrorbars pt 7 lc rgb 'black' title 'measured'\n";
}

}  // namespace

void write_fit_plot(const std::filesystem::path& folder, const std::vector<Measurement>& points,
                    const std::vector<FitResult>& fits) {
  io::make_output_folder(folder);
  write_fit_data(folder, points, fits);
  write_fit_script(folder, points, fits);
  io::run_gnuplot(folder, "fit.gp");
}

}  // namespace pendular::validation
