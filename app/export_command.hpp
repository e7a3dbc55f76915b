#pragma once
#include <CLI/CLI.hpp>

namespace pendular::cli {

/// `pendular export liggghts`: a case's collision as a LIGGGHTS 3.x input.
void register_export_command(CLI::App& app);

}  // namespace pendular::cli
