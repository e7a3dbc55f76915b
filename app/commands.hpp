#pragma once
/// The `pendular` subcommands (the command-line contract of docs/commands.md).
#include <optional>
#include <string>

#include "src/case_io.hpp"

namespace CLI {
class App;
}

namespace pendular::cli {

/// Registers every subcommand on the app; each one runs from its callback.
void register_commands(CLI::App& app);

}  // namespace pendular::cli
