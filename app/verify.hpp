#pragma once
#include <string>
#include <vector>

namespace pendular::cli {

struct VerifyOptions {
  std::vector<std::string> presets;  ///< empty: the default set
  std::string folder = "verify";
  bool quick = false;                ///< dt down to 1e-8 only (for a fast look)
};

/// `pendular verify`: the DEM against the reference for presets x criteria x a spread of St
/// (near St_c included) and dt from 1e-6 to 1e-9 s, both schemes: |e_DEM - e_ref|, observed
/// orders, the event where the error arises, the largest dt keeping |de| <= 1e-3 and <= 1e-6,
/// and the `paper` read-out against `film-exit` at the seed's stride. Writes tables and a plot
/// to the folder and prints the summary.
void run_verify(const VerifyOptions& options);

}  // namespace pendular::cli
