#pragma once
#include <string>

namespace pendular::cli {

/// `pendular validate` (also run by the main job): the seed's stated measurements
/// (validation/data) against the reference with the seed's parameters, the parameters fitted to
/// them, the seed's Fig. 3 regenerated, and what the numbers say about the seed's conclusion.
/// Writes report.md, report.json and plots to `folder`.
void write_validation_report(const std::string& folder);

}  // namespace pendular::cli
