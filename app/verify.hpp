#pragma once
#include <string>
#include <vector>

namespace pendular::cli {

struct VerifyOptions {
  std::vector<std::string> presets;  ///< empty: the default set
  std::string folder = "verify";
  bool quick = false;  ///< dt down to 1e-8 only (for a fast look)
};

/// `pendular verify`: the DEM convergence study (validation/dem_convergence.hpp) into the
/// folder, and its summary printed.
void run_verify(const VerifyOptions& options);

}  // namespace pendular::cli
