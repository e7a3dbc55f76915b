#include "app/plot.hpp"

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include <fmt/format.h>

#include "src/errors.hpp"

namespace pendular::cli {

bool plot_restitution(const std::string& folder, const std::string& name, const std::string& title,
                      const std::vector<Panel>& panels) {
  const std::filesystem::path script = std::filesystem::path(folder) / (name + ".gp");
  {
    std::ofstream gp(script);
    if (!gp) throw InputError(fmt::format("cannot write {}", script.string()));
    gp << "# e(St) per preset, written by pendular; run: gnuplot " << name << ".gp\n";
    gp << fmt::format("set terminal pngcairo size {},480 font ',10'\n", 560 * panels.size());
    gp << "set output '" << name << ".png'\n";
    gp << "set datafile separator ','\nset datafile commentschars '#'\n";
    gp << fmt::format("set multiplot layout 1,{} title '{}'\n", panels.size(), title);
    gp << "set xlabel 'St'\nset ylabel 'e'\nset xrange [0:20]\nset yrange [0:1]\nset key bottom right\nset grid\n";
    for (const Panel& p : panels) {
      gp << "set title '" << p.title << "'\nplot ";
      for (std::size_t i = 0; i < p.curves.size(); ++i) {
        gp << (i ? ", \\\n     " : "") << "'" << p.curves[i].csv << "' every ::1 using 1:3 with lines lw 2 title '"
           << p.curves[i].title << "'";
      }
      gp << "\n";
    }
    gp << "unset multiplot\n";
  }
  const std::string command = fmt::format("cd '{}' && gnuplot '{}.gp' 2>&1", folder, name);
  if (std::system("command -v gnuplot >/dev/null 2>&1") != 0) {
    fmt::print(stderr, "warning: gnuplot not found; plot script left at {}\n", script.string());
    return false;
  }
  if (std::system(command.c_str()) != 0) {
    fmt::print(stderr, "warning: gnuplot failed on {}\n", script.string());
    return false;
  }
  return true;
}

}  // namespace pendular::cli
