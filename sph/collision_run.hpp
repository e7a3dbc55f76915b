#pragma once
/// A planned SPH run of a case's film (sph/collision_plan.hpp): the solver from the plan, its
/// record of the sphere every tenth of an output interval (with the reference solver on the
/// same pair and truncated law for a free sphere-sphere run, sph/crosscheck.hpp), ParaView
/// snapshots, and the results folder. Failures leave it as InputError (the set-up refuses the
/// plan) or NumericalError (the solver fails), the errors of pendular/errors.hpp.
#include <cstddef>
#include <filesystem>
#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "sph/collision_plan.hpp"
#include "src/io/row_table.hpp"

namespace pendular::sph {

/// The sphere at one instant.
struct BodyRow {
  // (the fields after approach_speed_reference were added with the collision stage)
  double t = 0.0;                         ///< [s] since the start at the film's edge
  double gap = 0.0;                       ///< [m] surface gap (sphere-sphere: between the spheres)
  double approach_speed = 0.0;            ///< [m/s] relative
  double force_sph = 0.0;                 ///< [N] fluid force on the sphere along the axis
  double force_truncated_law = 0.0;       ///< [N] the truncated lubrication law at this gap and speed
  double gap_reference = 0.0;             ///< [m] reference solver (free sphere-sphere only, else NaN)
  double approach_speed_reference = 0.0;  ///< [m/s] as gap_reference
  double max_pressure = 0.0;              ///< [Pa] the largest fluid pressure now
  double force_contact = 0.0;             ///< [N] solid contact force on the sphere along the axis
};
const io::RowSchema<BodyRow>& body_schema();

/// What the collision stage reads from a run, as the reference solver reads a collision.
struct CollisionReadout {
  double e = 0.0;  ///< separation speed at the film's exit (gap back at h0) over v0; 0 when agglomerated
  bool rebound = false;
  /// The run reached a given sph.end_time while the spheres still parted: no e to report.
  bool separating_at_end = false;
  /// Stopped as a slow parting (sph.parting_floor): the separation speed then over v0, a bound
  /// on the e it would have left with; NaN otherwise.
  double e_bound = std::numeric_limits<double>::quiet_NaN();
  /// [Pa] the largest fluid pressure until the pair starts to separate (faster than 1e-3 v0:
  /// about the maximum overlap): the squeezed film's. In the separation the Reynolds film is in
  /// tension; what positive pressure a particle carries there comes from the parting film's
  /// disorder, reported as peak_exit_pressure.
  double peak_pressure = 0.0;
  double peak_pressure_gap = 0.0;   ///< [m] the gap then
  double peak_pressure_time = 0.0;  ///< [s]
  /// [Pa] the largest fluid pressure while the pair separates; NaN (null) if it never does
  double peak_exit_pressure = std::numeric_limits<double>::quiet_NaN();
  /// [Pa] the largest mean pressure of the fluid within two spacings of the axis until the pair
  /// starts to separate (as peak_pressure): the film's
  /// central pressure, where the Reynolds pressure peaks (peak_pressure is one particle's, and
  /// carries the compression spikes of particles squeezed before they leave a thin film)
  double peak_centre_pressure = 0.0;
  double closest_gap = 0.0;        ///< [m] the smallest gap of the smooth surfaces (negative: overlap)
  double max_overlap = 0.0;        ///< [m] of the solid contact (with rings: of the ring tips)
  double contact_duration = 0.0;   ///< [s] time in solid contact
  double removed_thin_film = 0.0;  ///< fluid particles removed from a gap below thin_film_gap
  /// Where the SPH force first fell 10 % below the truncated law on the approach (the film no
  /// longer resolved) [m]; NaN if it never did.
  double force_departure_gap = 0.0;
};

/// "rebound", "agglomerated", or "separating" (cut by a given end_time before the film's exit).
std::string collision_outcome(const CollisionReadout& o);

struct CollisionRunResult {
  std::vector<BodyRow> rows;
  /// approach: end_time | stop_gap | sphere stopped; collision: film exit | arrest | slow parting | end_time
  std::string stopped_by;
  std::optional<CollisionReadout> collision;  ///< the collision stage's read-out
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
/// gnuplot) sph.png. The folder is created only once the set-up has accepted the plan. A fluid
/// particle inside a wall (deeper than half a spacing) fails the run with NumericalError: the
/// speed of sound is too low to keep the fluid out, and the e would be meaningless.
CollisionRunResult run_collision(const SphRun& run, const std::filesystem::path& folder,
                                 const RunProgress& progress = {});

}  // namespace pendular::sph
