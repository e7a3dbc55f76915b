#pragma once
/// The validation report (`pendular validate`, also run by the main job): the seed's stated
/// measurements against the reference with the seed's parameters, the parameters fitted to them,
/// the seed's Fig. 3 regenerated, and what the numbers say about the seed's conclusion.
#include <filesystem>
#include <string>

namespace pendular::validation {

/// Writes report.md, report.json, the fit plot and fig3_hgt.{csv,gp,png} into `folder` (created
/// if needed), from the measured-data CSV `data_file` (validation/data/seed_measurements.csv).
void write_validation_report(const std::filesystem::path& folder, const std::string& data_file);

}  // namespace pendular::validation
