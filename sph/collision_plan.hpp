#pragma once
/// The [sph] table of a case file (README, "SPH"): how the film of the case is resolved, read
/// from the file and `--set sph.key=value`, and the plan of a run made from it, every value
/// checked against its range before anything is written. Bad input throws InputError naming the
/// field, its value and the allowed range.
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>
#include <toml++/toml.h>

#include "sph/setups.hpp"
#include "src/case.hpp"

namespace pendular::sph {

/// What faces the sphere: its mirror image (two equal spheres, the mid-plane a mirror), a
/// plane, or a plane with asperities in the 3D quarter domain.
enum class FilmGeometry { sphere_sphere, sphere_plane, rough_plane_3d };
/// The sphere starts at v0 and the film slows it (free) or it keeps v0 (prescribed).
enum class SphereMotion { free, prescribed };
std::string_view to_string(FilmGeometry g);
std::string_view to_string(SphereMotion m);

struct SphSettings {
  FilmGeometry geometry = FilmGeometry::sphere_sphere;
  SphereMotion motion = SphereMotion::free;
  std::optional<double> spacing;  ///< dx [m]; default: a sixteenth of the film
  double c0_factor = 600.0;       ///< C0 = c0_factor v0 (the seed's PASIMODO choice)
  double h_ratio = 1.3;
  double delta = 0.1;
  double density_scale = 1.0;             ///< fluid density multiplier (mass scaling)
  std::optional<double> domain_radius;    ///< [m]; default model.domain_radius, else where the gap doubles
  std::optional<double> end_time;         ///< [s]; default: until the gap is stop_gap spacings
  double stop_gap = 5.0;                  ///< [spacings] stop below this gap (SPH does not resolve less)
  std::optional<double> output_interval;  ///< [s] between particle snapshots; default 1/40 of h0 / v0
  double asperity_radius = 0.0;           ///< rough-plane-3d: hemispherical asperities [m] (0: smooth)
  double asperity_pitch = 0.0;            ///< rough-plane-3d: their square grid's pitch [m]
};

/// Sets `key` of the [sph] table (geometry and motion parsed to their enums here, once).
void apply_sph_key(SphSettings& s, const std::string& key, const toml::node& node);

/// The settings of a case file's [sph] table, then the `sph.` assignments among `sets` in
/// order; the other assignments (the case's own) are returned in `case_sets`.
SphSettings read_sph_settings(const std::string& case_file, const std::vector<std::string>& sets,
                              std::vector<std::string>& case_sets);

/// Everything a run needs, checked before anything is written.
struct SphRun {
  Case c;
  double v0;
  SphSettings settings;
  SphereGapSpec spec;  ///< r-z; for rough-plane-3d the shared sizes (spec3 the rest)
  RoughSphereSpec spec3;
  bool spatial;  ///< rough-plane-3d
  bool sphere_sphere;
  double stop_gap;         ///< [m], sphere to plane / mid-plane
  double end_time;         ///< [s]
  double output_interval;  ///< [s]
};

/// The run of case `c` at impact speed `v0` with settings `s`.
SphRun plan(const Case& c, double v0, const SphSettings& s);

/// The settings as the run's summary reports them (defaults resolved).
nlohmann::json settings_json(const SphRun& r);

}  // namespace pendular::sph
