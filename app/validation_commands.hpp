#pragma once
namespace CLI {
class App;
}
#include <string>

namespace pendular::cli {
/// `pendular validate`'s work, also run by the main job: the validation report
/// (validation/validation_report.hpp) from the seed's measurements into `folder`, and a line
/// saying so.
void run_validation_report(const std::string& folder);

/// `track`, `synthesize-track`, `fit`, `film`, `synthesize`, `validate` and `discrepancy`.
void register_validation_commands(CLI::App& app);
}  // namespace pendular::cli
