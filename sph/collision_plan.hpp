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

#include "sph/rough_pair.hpp"
#include "sph/setups.hpp"
#include "src/case.hpp"

namespace pendular::sph {

/// What faces the sphere: its mirror image (two equal spheres, the mid-plane a mirror), a
/// plane, a plane with asperities in the 3D quarter domain, or (3D, the whole collision) its
/// equal partner with both carrying hemispherical asperities (sph/rough_pair.hpp).
enum class FilmGeometry { sphere_sphere, sphere_plane, rough_plane_3d, rough_spheres_3d };
/// The sphere starts at v0 and the film slows it (free) or it keeps v0 (prescribed).
enum class SphereMotion { free, prescribed };
/// What a run follows: the whole collision, from film contact through solid contact and rebound
/// until the spheres separate (e read at the film's exit), or the approach only, until the gap
/// is stop_gap spacings (a force-gap check of the lubrication law).
enum class SphStage { collision, approach };
/// The fluid at t = 0: the Reynolds film of the impact speed (sph/setups.hpp, LubricationField),
/// or at rest at p = 0 under the moving sphere (which rings acoustically for ~100 us).
enum class FilmStart { lubrication, rest };
/// The liquid left in a gap narrower than thin_film_gap spacings: kept (compressed by the equation
/// of state; it must not enter the walls), or removed from the model (a film the particles cannot
/// resolve; its mass is reported).
enum class ThinFilm { keep, remove };
/// What the fluid's density multiplier k (density_scale) keeps: the film's stiffness rho0 C0^2,
/// the sound speed then C0 / sqrt(k) (mass scaling proper: the liquid k times heavier, as
/// compressible as the real one at C0), or the sound speed C0 (the film k times stiffer).
enum class MassScaling { stiffness, sound_speed };
std::string_view to_string(FilmGeometry g);
std::string_view to_string(SphereMotion m);
std::string_view to_string(SphStage s);
std::string_view to_string(FilmStart s);
std::string_view to_string(ThinFilm t);
std::string_view to_string(MassScaling m);
std::string_view to_string(Alignment a);

struct SphSettings {
  SphStage stage = SphStage::collision;
  FilmGeometry geometry = FilmGeometry::sphere_sphere;
  SphereMotion motion = SphereMotion::free;
  std::optional<double> spacing;  ///< dx [m]; default: a sixteenth of the film
  double c0_factor = 600.0;       ///< C0 = c0_factor v0 (the seed's PASIMODO choice); see mass_scaling
  double h_ratio = 1.3;
  double delta = 0.1;
  double cfl = 0.3;                                   ///< acoustic Courant number of the time step
  double viscous_factor = 0.08;                       ///< viscous step: dt <= viscous_factor (2/D) h^2 / nu
  double density_scale = 1.0;                         ///< fluid density multiplier k (mass scaling)
  MassScaling mass_scaling = MassScaling::stiffness;  ///< what k keeps: rho0 C0^2, or C0
  std::optional<double> domain_radius;                ///< [m]; default model.domain_radius, else where the gap doubles
  std::optional<double> end_time;                     ///< [s]; default: until the gap is stop_gap spacings
  double stop_gap = 5.0;                              ///< [spacings] stop below this gap (SPH does not resolve less)
  std::optional<double> output_interval;              ///< [s] between particle snapshots; default 1/40 of h0 / v0
  double asperity_radius = 0.0;                       ///< 3D: hemispherical asperities [m] (0: smooth)
  double asperity_pitch = 0.0;                        ///< 3D: their square grid's pitch [m]
  std::optional<Alignment> alignment;  ///< rough-spheres-3d: tip on tip (default central), or tip into a trough
  double ring_radius = 0.0;            ///< sphere-sphere (r-z): ring roughness, semicircular ridges [m] (0: smooth)
  double ring_pitch = 0.0;             ///< their spacing along the sphere's surface [m]
  std::optional<FilmStart> start;      ///< default: lubrication in r-z, rest in 3D (no film solution over asperities)
  ThinFilm thin_film = ThinFilm::remove;
  double thin_film_gap = 0.5;  ///< [spacings] local gap (sphere to mid-plane or plane) below which the film is thin
  double cavitation_pressure = -101325.0;  ///< [Pa] gauge: the fluid's pressure floor (-1 atm: vacuum)
  /// [v0] a pair parting slower than this, out of contact and no faster after a tenth of a film
  /// crossing than when it fell below, sticks: e below it
  double parting_floor = 0.01;
  int threads = 0;             ///< OpenMP threads; 0: chosen from the cores and the load
  double max_particles = 3e6;  ///< refuse a run of more particles (override: raise it)
};

/// "sphere-sphere", "sphere-plane", "rough-plane-3d" or "rough-spheres-3d"; InputError naming
/// sph.geometry otherwise.
FilmGeometry parse_geometry(const std::string& text);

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
  SphereGapSpec spec;     ///< r-z; in 3D the shared sizes (spec3 or pair3 the rest)
  RoughSphereSpec spec3;  ///< rough-plane-3d
  RoughPairSpec pair3;    ///< rough-spheres-3d
  bool spatial;           ///< rough-plane-3d or rough-spheres-3d
  bool sphere_sphere;     ///< two equal spheres (r-z sphere-sphere or rough-spheres-3d): spec.gap is half theirs
  [[nodiscard]] bool rough_pair() const { return settings.geometry == FilmGeometry::rough_spheres_3d; }
  double stop_gap;         ///< [m], sphere to plane / mid-plane (approach stage)
  double end_time;         ///< [s]
  double output_interval;  ///< [s]
  double particles;        ///< estimated particle count (fluid and walls)
  double memory;           ///< estimated memory [bytes]
  int threads;             ///< OpenMP threads the run uses
  /// Write the particles as frame_K.csv (r, z, pressure, owner) at five moments of the run's own
  /// collision (sph/field_frames.hpp): the pressure-field pictures of a study.
  bool field_frames = false;
};

/// The particles of a plan before any is made: fluid by the gap's area (r-z) or volume (3D) over
/// the lattice cell, walls by the layers over the surfaces' extent; and the memory they take.
struct ResourceEstimate {
  double particles;
  double memory;  ///< [bytes]
};
ResourceEstimate estimate_resources(const SphRun& run);
/// OpenMP threads for a run of `particles` when asked for `requested` (0: automatic: one per core
/// not busy by the 1-minute load average, one for runs too small to share, at least one). A run's
/// digits do not depend on the count (each particle's sums keep their order, the bodies' forces
/// are summed in particle order).
int choose_threads(int requested, double particles);

/// The run of case `c` at impact speed `v0` with settings `s`.
SphRun plan(const Case& c, double v0, const SphSettings& s);

/// The settings as the run's summary reports them (defaults resolved).
nlohmann::json settings_json(const SphRun& r);

}  // namespace pendular::sph
