#pragma once
namespace CLI {
class App;
}
namespace pendular::cli {
/// `track`, `synthesize-track`, `fit` and `validate` (issue 5).
void register_validation_commands(CLI::App& app);
}  // namespace pendular::cli
