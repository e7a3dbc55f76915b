#include "validation/fit_plot.hpp"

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

void write_fit_script(const std::filesystem::path& folder, const std::vector<Measurement>& points,
                      const std::vector<FitResult>& fits) {
  std::map<std::string, int> names;  // the order of fit_curves.csv's blocks
  for (const auto& m : points) names.emplace(m.series, 0);
  std::string curves;
  int index = 0;
  for (const auto& [name, unused] : names) {
    curves += fmt::format("'fit_curves.csv' index {} using 1:2 with lines lw 2 title {} noenhanced, ", index++,
                          io::gnuplot_quoted(name));
  }
  std::ofstream gp(folder / "fit.gp");
  gp << "set terminal pngcairo size 800,560 font ',10'\nset output 'fit.png'\nset datafile separator ','\n"
     << "set xlabel 'St'\nset ylabel 'e'\nset xrange [0:20]\nset yrange [0:1]\nset key bottom right\nset grid\n"
     << "set title "
     << io::gnuplot_quoted("measured e(St) and the fitted model (" + to_string(fits.front().param) + ")")
     << " noenhanced\n"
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
