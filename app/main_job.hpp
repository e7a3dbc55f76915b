#pragma once
#include <string>

namespace pendular::cli {

/// The main job (README command 1): for every preset, with the glass-transition criterion
/// (P_gt = 9 MPa) and with the constant criterion (h_min = the preset's roughness), the e(St)
/// table over St 0.5-20 and St_c, written to `folder` as HDF5 + CSV, a plot of e(St) per
/// material, and a printed summary of St_c per preset and criterion.
void run_main_job(const std::string& folder, int points);

}  // namespace pendular::cli
