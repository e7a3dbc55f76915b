#pragma once
/// Plots through gnuplot (Debian's gnuplot-nox): a script beside the data, run if gnuplot is
/// installed; without it the script stays for later and a warning says so.
#include <string>
#include <vector>

namespace pendular::cli {

struct Curve {
  std::string csv;    ///< CSV file written by io::write_table, relative to the plot's folder
  std::string title;
};

struct Panel {
  std::string title;
  std::vector<Curve> curves;
};

/// e(St) panels side by side (the seed's Fig. 12 layout without the measurements) into
/// folder/name.png; the script is folder/name.gp. Returns false if gnuplot could not run.
bool plot_restitution(const std::string& folder, const std::string& name, const std::string& title,
                      const std::vector<Panel>& panels);

}  // namespace pendular::cli
