#pragma once
/// The drainage curve h0(t) of a series of backlit images (the seed's Fig. 7): the film
/// thickness of each image (validation/film.hpp) against its time, as a table and a plot.
#include <filesystem>
#include <string>
#include <vector>

#include "validation/film.hpp"

namespace pendular::validation {

/// Writes drainage.csv (time, thickness, its sigma, image; the settings as metadata), drainage.gp
/// and (with gnuplot) drainage.png into `folder`, created if needed. images, times and results
/// are in step, one entry per image.
void write_drainage(const std::filesystem::path& folder, const std::vector<std::string>& images,
                    const std::vector<double>& times, const std::vector<FilmResult>& results,
                    const FilmSettings& settings);

}  // namespace pendular::validation
