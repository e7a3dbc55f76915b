#include "validation/drainage.hpp"

#include <fstream>

#include "src/io/atomic_file.hpp"
#include "src/io/gnuplot.hpp"
#include "src/io/metadata.hpp"
#include "src/io/row_table.hpp"

namespace pendular::validation {
namespace {

struct DrainageRow {
  double time = 0.0, thickness = 0.0, thickness_sigma = 0.0;
  std::string image;
};

const io::RowSchema<DrainageRow>& drainage_schema() {
  static const io::RowSchema<DrainageRow> schema = {
      {"time", "s", "time of the image", &DrainageRow::time},
      {"thickness", "m", "film thickness h0 (Eq. 19 offset applied)", &DrainageRow::thickness},
      {"thickness_sigma", "m", "half a pixel", &DrainageRow::thickness_sigma},
      {"image", "-", "image file", &DrainageRow::image}};
  return schema;
}

}  // namespace

void write_drainage(const std::filesystem::path& folder, const std::vector<std::string>& images,
                    const std::vector<double>& times, const std::vector<FilmResult>& results,
                    const FilmSettings& settings) {
  io::make_output_folder(folder);
  std::vector<DrainageRow> rows;
  for (std::size_t i = 0; i < results.size(); ++i) {
    rows.push_back({times[i], results[i].thickness, results[i].thickness_sigma, images[i]});
  }
  nlohmann::json meta = io::build_metadata();
  meta["pixel_size"] = settings.pixel_size;
  meta["radius"] = settings.radius;
  meta["microsphere_radius"] = settings.microsphere_radius;
  meta["method"] = "Otsu threshold, maximum of the Euclidean distance transform (OpenCV), minus R and R_m + 2R_m/3";
  io::write_table((folder / "drainage.csv").string(), io::row_table(rows, drainage_schema(), meta));
  {
    std::ofstream gp(folder / "drainage.gp");
    gp << "set terminal pngcairo size 700,480 font ',10'\nset output 'drainage.png'\nset datafile separator ','\n"
       << "set xlabel 't [s]'\nset ylabel 'h_0 [µm]'\nset grid\nset title 'film drainage (seed Fig. 7)'\n"
       << "plot 'drainage.csv' every ::1 using 1:($2*1e6):($3*1e6) with yerrorlines pt 7 title 'h_0'\n";
  }
  io::run_gnuplot(folder, "drainage.gp");
}

}  // namespace pendular::validation
