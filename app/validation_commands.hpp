#pragma once
namespace CLI {
class App;
}
#include <string>
#include <vector>

#include "validation/fitting.hpp"

namespace pendular::cli {
/// e(St) of the fitted model per series with the measured points and their error bars (the
/// seed's Fig. 12 layout): fit_points.csv, fit_curves.csv, fit.gp and fit.png in `folder`.
void write_fit_plot(const std::string& folder, const std::vector<validation::Measurement>& points,
                    const std::vector<validation::FitResult>& fits);

/// `track`, `synthesize-track`, `fit` and `validate` (issue 5).
void register_validation_commands(CLI::App& app);
}  // namespace pendular::cli
