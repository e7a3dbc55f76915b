#pragma once
#include <CLI/CLI.hpp>

namespace pendular::cli {

/// `pendular compare`: another integrator's e (a results CSV) against the reference solver.
void register_compare_command(CLI::App& app);

}  // namespace pendular::cli
