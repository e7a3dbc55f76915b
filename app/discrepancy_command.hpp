#pragma once
#include <CLI/CLI.hpp>

namespace pendular::cli {

/// `pendular discrepancy --data FILE.csv --baseline glass-transition|constant [--effects LIST]
/// [--report DIR] [--json]` (validation/discrepancy.hpp).
void add_discrepancy(CLI::App& app);

}  // namespace pendular::cli
