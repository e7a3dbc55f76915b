#pragma once
/// The plot of a fit to measured points (the seed's Fig. 12 layout): e(St) of the fitted model per
/// series with the measured points and their error bars.
#include <filesystem>
#include <vector>

#include "validation/fitting.hpp"

namespace pendular::validation {

/// Writes fit_points.csv, fit_curves.csv and fit.gp into `folder` (created if needed) and, with
/// gnuplot installed, fit.png. Each series' curve is drawn at its own fit's value where `fits`
/// holds one for it, else at the first fit's.
void write_fit_plot(const std::filesystem::path& folder, const std::vector<Measurement>& points,
                    const std::vector<FitResult>& fits);

}  // namespace pendular::validation
