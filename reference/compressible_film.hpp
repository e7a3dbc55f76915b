#pragma once
/// The compressible Reynolds film: the squeezed liquid between two equal spheres (or a sphere and
/// a plane) closing along their line of centres, in the thin-film limit, with the liquid's density
/// following the Tait equation of a weakly compressible SPH fluid. It is the continuum that such an
/// SPH film tends to as its spacing goes to zero at a fixed artificial sound speed, so it says what
/// the SPH's e converges to at that sound speed, and how the sound speed moves it; as the
/// stiffness grows it becomes the rigid incompressible film of the truncated law.
///
/// Mass per unit area sigma = rho h (Reynolds 1886, with the density kept inside the flux as in
/// gas-film lubrication; e.g. Hamrock, Schmid & Jacobson, Fundamentals of Fluid Film Lubrication,
/// 2nd ed. 2004, ch. 7, without sliding):
///   d(rho h)/dt = (1/r) d/dr ( r rho h^3 / (12 mu) dp/dr ),
///   h(r, t) = H(t) + sum over the two surfaces of (R - sqrt(R^2 - r^2))   (a plane: 0; or
///             r^2 / (2 r*), the lubrication laws' parabolic profile, r* the reduced radius),
///   p = max( B ((rho / rho0)^7 - 1), p_c )    (Tait, B = rho0 C0^2 / 7; p_c the cavitation floor),
/// with no flux at r = 0 and p = 0 at the domain radius R_d, where the liquid outside is at rest at
/// rho0; the spheres: m* dV/dt = -F, dH/dt = -V, F = 2 pi integral_0^R_d p r dr. The fluid's
/// inertia is left out (the film's Reynolds number is far below one).
///
/// Finite volumes on a uniform radial grid (method of lines), integrated by CVODE's BDF with a
/// dense direct linear solver. The run starts at H = h0, V = v0, either in the incompressible film
/// of v0 (the SPH's "lubrication" start) or at rest (p = 0), and ends as the reference solver's
/// film-exit read-out does: rebound when the separating pair is back at h0 (e = its speed there
/// over v0), agglomerated when the pair arrests (the relative speed below 1e-3 v0 after it parted
/// faster, or below it for 0.1 h0 / v0 before), or "contact" when the surfaces reach the contact
/// gap, where the solids would take over (this model has no contact law: no e then).
#include <limits>
#include <string>

#include "src/case.hpp"
#include "src/outcome.hpp"

namespace pendular {

struct CompressibleFilmSpec {
  double radius = 0.0;        ///< one sphere's radius [m]
  double other_radius = 0.0;  ///< the other's [m]; infinite: a plane
  /// The spheres' own surfaces (R - sqrt(R^2 - r^2) each, as the SPH builds them), else their
  /// parabolic approximation r^2 / (2 r*) of the lubrication laws (r* the reduced radius).
  bool exact_profile = true;
  double reduced_mass = 0.0;                                              ///< m* [kg]
  double viscosity = 0.0;                                                 ///< mu [Pa s]
  double stiffness = 0.0;                                                 ///< Tait's B = rho0 C0^2 / 7 [Pa]
  double cavitation_pressure = -std::numeric_limits<double>::infinity();  ///< p_c [Pa gauge]
  double domain_radius = 0.0;                                             ///< R_d [m]
  double film_thickness = 0.0;  ///< h0: the surface gap at the start and at the film's exit [m]
  double contact_gap = 1e-9;    ///< the surfaces' gap at which the solids touch [m]
  bool lubrication_start = true;
  int cells = 200;     ///< radial finite volumes (the seed pair's closest gap to 1e-4 at 100)
  double rtol = 1e-8;  ///< CVODE's relative tolerance
  double end_time = std::numeric_limits<double>::infinity();  ///< [s]
};

struct CompressibleFilmResult {
  std::string outcome;                                              ///< rebound | agglomerated | contact | time limit
  double e = 0.0;                                                   ///< rebound: the separation speed at h0 over v0
  double closest_gap = 0.0;                                         ///< [m] the smallest H
  double closest_time = 0.0;                                        ///< [s]
  double contact_speed = std::numeric_limits<double>::quiet_NaN();  ///< [m/s] approach speed at the contact gap
  double peak_pressure = 0.0;       ///< [Pa] largest film pressure before the pair separates
  double peak_density_ratio = 0.0;  ///< rho / rho0 there
  double peak_recoil_speed = 0.0;   ///< [m/s] largest separation speed
  double end_time = 0.0;            ///< [s] when the run ended
  SolverStats stats;
};

/// The film of case c: its spheres, reduced mass, viscosity, film thickness and domain radius
/// (model.domain_radius, required: InputError without it), at Tait stiffness B [Pa], without a
/// cavitation floor.
CompressibleFilmSpec compressible_film_of(const Case& c, double stiffness);

/// Validates the spec (InputError naming the field) and runs the film from v0 [m/s]; CVODE's
/// failures become NumericalError with its diagnosis.
CompressibleFilmResult solve_compressible_film(const CompressibleFilmSpec& spec, double v0);

}  // namespace pendular
