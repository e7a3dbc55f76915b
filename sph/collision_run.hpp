#pragma once
/// A planned SPH run of a case's film (sph/collision_plan.hpp): the solver from the plan, its
/// record of the sphere every tenth of an output interval (with the reference solver on the
/// same pair and truncated law for a free sphere-sphere run, sph/crosscheck.hpp), ParaView
/// snapshots, and the results folder. Failures leave it as InputError (the set-up refuses the
/// plan) or NumericalError (the solver fails), the errors of src/errors.hpp.
#include <cstddef>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "sph/collision_plan.hpp"
#include "src/io/row_table.hpp"

namespace pendular::sph {

/// The sphere at one instant.
struct BodyRow {
  double t = 0.0;                         ///< [s] since the start at the film's edge
  double gap = 0.0;                       ///< [m] surface gap (sphere-sphere: between the spheres)
  double approach_speed = 0.0;            ///< [m/s] relative
  double force_sph = 0.0;                 ///< [N] fluid force on the sphere along the axis
  double force_truncated_law = 0.0;       ///< [N] the truncated lubrication law at this gap and speed
  double gap_reference = 0.0;             ///< [m] reference solver (free sphere-sphere only, else NaN)
  double approach_speed_reference = 0.0;  ///< [m/s] as gap_reference
};
const io::RowSchema<BodyRow>& body_schema();

struct CollisionRunResult {
  std::vector<BodyRow> rows;
  std::string stopped_by;  ///< end_time | stop_gap | sphere stopped
  /// The run's summary: build, case, settings, solver statistics, stopped_by and the final row
  /// (summary.json, and what `pendular sph --json` prints).
  nlohmann::json summary;
  long steps = 0;
  std::size_t particles = 0, fluid_particles = 0;
};

/// Progress in thousandths of the run: (done, 1000).
using RunProgress = std::function<void(std::size_t done, std::size_t total)>;

/// Runs the plan (r-z, or the 3D quarter domain for rough-plane-3d) and writes its results into
/// `folder`: body.csv, body.h5, summary.json, particles.pvd with its snapshots, sph.gp and (with
/// gnuplot) sph.png. The folder is created only once the set-up has accepted the plan.
CollisionRunResult run_collision(const SphRun& run, const std::filesystem::path& folder,
                                 const RunProgress& progress = {});

}  // namespace pendular::sph
