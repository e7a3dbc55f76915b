#pragma once
/// The pressure-field pictures of a run (a study's figure of five moments, coarse and fine):
/// frame_K.csv written when the run itself reaches each moment, so every resolution shows its own
/// contact and its own peak (a timeline planned from another model misses both when the SPH film
/// touches early or never).
#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

#include "sph/collision_plan.hpp"
#include "sph/solver.hpp"

namespace pendular::sph {

/// One particle of a pressure-field frame.
struct FrameRow {
  double r, z, pressure, owner;
};

/// The moments, in the order of the frames:
/// 0 the approach at half the starting gap; 1 the first solid contact (of the surfaces, or of the
/// rings' or asperities' tips), or the closest approach if the pair parts or the run ends
/// without one; 2 the squeezed film's peak (the largest fluid pressure before the pair separates,
/// as the run's peak_pressure); 3 and 4 the separation at 0.2 and 0.6 of the starting gap.
/// A moment the run never reached (it arrested, or stopped on the approach) is drawn from the
/// run's last state, and its frame says so ("last state (no ...)").
enum class FieldMoment { half_gap, contact, peak, parting, leaving };
inline constexpr std::size_t field_moment_count = 5;
/// The moment's name in a frame's metadata and a picture's title.
std::string field_moment_name(FieldMoment m);

template <int D>
class FieldFrames {
 public:
  /// Frames into `folder` when `run.field_frames`, nothing otherwise; `start_gap` is the pair's
  /// surface gap at t = 0 [m].
  FieldFrames(const SphRun& run, std::filesystem::path folder, double start_gap);
  /// After each step: the surface gap [m], the solids' gap (negative in contact) [m], whether the
  /// pair is separating, and the largest fluid pressure now [Pa].
  void observe(const Solver<D>& s, double gap, double solid_gap, bool separating, double p_max);
  /// Whether this run writes frames (observe does nothing otherwise).
  [[nodiscard]] bool enabled() const { return enabled_; }
  /// At the end of the run: the moments not yet written, from what was kept or the final state.
  void finish(const Solver<D>& s);

 private:
  struct Kept {
    std::vector<FrameRow> rows;
    double t = 0.0, gap = 0.0;
    bool valid = false;
  };
  void fill(const Solver<D>& s, std::vector<FrameRow>& rows) const;
  [[nodiscard]] std::vector<FrameRow> particles(const Solver<D>& s) const;
  void keep(const Solver<D>& s, double gap, Kept& k) const;
  [[nodiscard]] bool due(FieldMoment m) const;
  /// the closest approach (if no contact was written) and the peak, kept until the approach ended
  void write_kept();
  /// frame_K.csv of moment m, its metadata naming what it shows (`moment`)
  void write(FieldMoment m, const std::vector<FrameRow>& rows, double t, double gap, const std::string& moment);

  const SphRun& run_;
  std::filesystem::path folder_;
  double start_gap_, last_gap_, parting_gap_;  ///< parting_gap_: the gap when the pair began to part
  bool enabled_;
  bool written_[field_moment_count] = {};
  Kept closest_, peak_;
  double closest_gap_, peak_pressure_;
};

extern template class FieldFrames<2>;
extern template class FieldFrames<3>;

}  // namespace pendular::sph
