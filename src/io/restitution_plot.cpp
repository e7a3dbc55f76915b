#include "src/io/restitution_plot.hpp"

#include <fstream>

#include <fmt/format.h>

#include "pendular/errors.hpp"
#include "src/io/gnuplot.hpp"

namespace pendular::io {

bool plot_restitution(const std::filesystem::path& folder, const std::string& name, const std::string& title,
                      const std::vector<PlotPanel>& panels) {
  const std::filesystem::path script = folder / (name + ".gp");
  {
    std::ofstream gp(script);
    if (!gp) throw InputError(fmt::format("cannot write {}", script.string()));
    gp << "# e(St) per preset, written by pendular; run: gnuplot " << name << ".gp\n";
    gp << fmt::format("set terminal pngcairo size {},480 font ',10'\n", 560 * panels.size());
    gp << "set output " << gnuplot_quoted(name + ".png") << "\n";
    gp << "set datafile separator ','\nset datafile commentschars '#'\n";
    gp << fmt::format("set multiplot layout 1,{} title {}\n", panels.size(), gnuplot_quoted(title));
    gp << "set xlabel 'St'\nset ylabel 'e'\nset xrange [0:20]\nset yrange [0:1]\nset key bottom right\nset grid\n";
    for (const PlotPanel& p : panels) {
      gp << "set title " << gnuplot_quoted(p.title) << "\nplot ";
      for (std::size_t i = 0; i < p.curves.size(); ++i) {
        gp << (i ? ", \\\n     " : "") << gnuplot_quoted(p.curves[i].csv)
           << " every ::1 using 1:3 with lines lw 2 title " << gnuplot_quoted(p.curves[i].title);
      }
      gp << "\n";
    }
    gp << "unset multiplot\n";
  }
  return run_gnuplot(folder, name + ".gp");
}

}  // namespace pendular::io
