#pragma once
/// `pendular sph CASE.toml`: the SPH module on a case's film (sph/), with its [sph] table.
#include <CLI/CLI.hpp>

namespace pendular::cli {

void register_sph_command(CLI::App& app);
void register_sph_study_command(CLI::App& app);

}  // namespace pendular::cli
