#include "sph/field_frames.hpp"

#include <cmath>
#include <limits>
#include <numbers>
#include <utility>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "src/io/row_table.hpp"

namespace pendular::sph {

std::string field_moment_name(FieldMoment m) {
  switch (m) {
    case FieldMoment::half_gap: return "half gap";
    case FieldMoment::contact: return "contact";
    case FieldMoment::peak: return "peak pressure";
    case FieldMoment::parting: return "parting, 0.2 h0";
    case FieldMoment::leaving: return "parting, 0.6 h0";
  }
  return "?";
}

template <int D>
FieldFrames<D>::FieldFrames(const SphRun& run, std::filesystem::path folder, double start_gap)
    : run_(run),
      folder_(std::move(folder)),
      start_gap_(start_gap),
      last_gap_(start_gap),
      parting_gap_(std::numeric_limits<double>::quiet_NaN()),
      enabled_(run.field_frames),
      closest_gap_(std::numeric_limits<double>::infinity()),
      peak_pressure_(-std::numeric_limits<double>::infinity()) {}

template <int D>
void FieldFrames<D>::fill(const Solver<D>& s, std::vector<FrameRow>& rows) const {
  rows.clear();
  for (std::size_t i = 0; i < s.particle_count(); ++i) {
    const Vec<D>& x = s.position(i);
    double r = x[0];
    if constexpr (D == 3) {  // the diagonal section x = y, which holds asperities of both grids
      if (std::abs(x[0] - x[1]) / std::numbers::sqrt2 >= 0.75 * run_.spec.numerics.spacing) continue;
      r = (x[0] + x[1]) / std::numbers::sqrt2;
    }
    rows.push_back({r, x[D - 1], s.pressure(i), static_cast<double>(s.owner(i))});
  }
}

template <int D>
std::vector<FrameRow> FieldFrames<D>::particles(const Solver<D>& s) const {
  std::vector<FrameRow> rows;
  fill(s, rows);
  return rows;
}

template <int D>
void FieldFrames<D>::keep(const Solver<D>& s, double gap, Kept& k) const {
  fill(s, k.rows);  // the kept buffer refilled in place: no allocation a step
  k.t = s.time();
  k.gap = gap;
  k.valid = true;
}

template <int D>
void FieldFrames<D>::write(FieldMoment m, const std::vector<FrameRow>& rows, double t, double gap,
                           const std::string& moment) {
  static const io::RowSchema<FrameRow> schema = {
      {"r", "m", "radial position (3D: s = (x + y) / sqrt 2 in the section x = y)", &FrameRow::r},
      {"z", "m", "axial position above the mid-plane or plane", &FrameRow::z},
      {"pressure", "Pa", "gauge pressure (boundary particles: the wall's extrapolated pressure)", &FrameRow::pressure},
      {"owner", "-", "-1 fluid, else the body (0 the sphere, 1 the plane)", &FrameRow::owner}};
  const auto k = static_cast<std::size_t>(m);
  const nlohmann::json meta = {
      {"t", t}, {"gap", gap}, {"frame", k}, {"moment", moment}, {"spacing", run_.spec.numerics.spacing}};
  io::write_table((folder_ / fmt::format("frame_{}.csv", k)).string(), io::row_table(rows, schema, meta));
  written_[k] = true;
}

template <int D>
bool FieldFrames<D>::due(FieldMoment m) const {
  return !written_[static_cast<std::size_t>(m)];
}

template <int D>
void FieldFrames<D>::write_kept() {
  if (due(FieldMoment::contact) && closest_.valid) {
    write(FieldMoment::contact, closest_.rows, closest_.t, closest_.gap, "closest approach, no contact");
  }
  if (due(FieldMoment::peak) && peak_.valid) {
    write(FieldMoment::peak, peak_.rows, peak_.t, peak_.gap, field_moment_name(FieldMoment::peak));
  }
  closest_ = Kept{};
  peak_ = Kept{};
}

template <int D>
void FieldFrames<D>::observe(const Solver<D>& s, double gap, double solid_gap, bool separating, double p_max) {
  if (!enabled_) return;
  last_gap_ = gap;
  if (due(FieldMoment::half_gap) && gap <= 0.5 * start_gap_)
    write(FieldMoment::half_gap, particles(s), s.time(), gap, field_moment_name(FieldMoment::half_gap));
  if (!separating) {
    if (due(FieldMoment::contact)) {
      if (solid_gap < 0.0) {
        write(FieldMoment::contact, particles(s), s.time(), gap, field_moment_name(FieldMoment::contact));
        closest_ = Kept{};
      } else if (gap < closest_gap_) {
        closest_gap_ = gap;
        keep(s, gap, closest_);
      }
    }
    if (p_max > peak_pressure_) {
      peak_pressure_ = p_max;
      keep(s, gap, peak_);
    }
    return;
  }
  write_kept();  // separating: the approach's moments are over
  if (std::isnan(parting_gap_)) parting_gap_ = gap;
  // a pair that starts to part beyond the mark (a film that stopped it far out) is past it already
  auto label = [&](FieldMoment m, double mark) {
    return parting_gap_ >= mark
               ? fmt::format("parting from {:.3g} um (past {})", 1e6 * parting_gap_, field_moment_name(m))
               : field_moment_name(m);
  };
  if (due(FieldMoment::parting) && gap >= 0.2 * start_gap_)
    write(FieldMoment::parting, particles(s), s.time(), gap, label(FieldMoment::parting, 0.2 * start_gap_));
  if (due(FieldMoment::leaving) && gap >= 0.6 * start_gap_)
    write(FieldMoment::leaving, particles(s), s.time(), gap, label(FieldMoment::leaving, 0.6 * start_gap_));
}

template <int D>
void FieldFrames<D>::finish(const Solver<D>& s) {
  if (!enabled_) return;
  write_kept();  // a run that never separated (it ended in arrest or at end_time)
  const std::vector<FrameRow> last = particles(s);
  for (std::size_t k = 0; k < field_moment_count; ++k) {
    const auto m = static_cast<FieldMoment>(k);
    if (due(m)) write(m, last, s.time(), last_gap_, "last state (no " + field_moment_name(m) + ")");
  }
}

template class FieldFrames<2>;
template class FieldFrames<3>;

}  // namespace pendular::sph
