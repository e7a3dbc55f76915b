#pragma once
/// e(St) plots of the main job through gnuplot (src/io/gnuplot.hpp): a script beside the data,
/// run if gnuplot is installed; without it the script stays for later and a warning says so.
#include <filesystem>
#include <string>
#include <vector>

namespace pendular::io {

struct PlotCurve {
  std::string csv;  ///< CSV file written by io::write_table, relative to the plot's folder
  std::string title;
};

struct PlotPanel {
  std::string title;
  std::vector<PlotCurve> curves;
};

/// e(St) panels side by side (the seed's Fig. 12 layout without the measurements) into
/// folder/name.png; the script is folder/name.gp. Returns false if gnuplot could not run.
bool plot_restitution(const std::filesystem::path& folder, const std::string& name, const std::string& title,
                      const std::vector<PlotPanel>& panels);

}  // namespace pendular::io
