#pragma once
/// A collision case: the two spheres, the liquid film and the model switches (docs/model.md,
/// docs/case-file.md).
/// SI units throughout. Sphere i is the dry striker, sphere j the wetted target at rest.
#include <optional>
#include <string>
#include <string_view>

#include "src/effects.hpp"
#include "src/switches.hpp"

namespace pendular {

/// One sphere's material and size.
struct Sphere {
  double radius = 12.7e-3;        ///< r [m]
  double density = 7960.0;        ///< rho_s [kg/m^3]
  double youngs_modulus = 200e9;  ///< E [Pa]
  double poisson_ratio = 0.265;   ///< nu [-]
};

/// The liquid film on the target sphere.
struct Liquid {
  double viscosity = 3.0;          ///< mu [Pa s]
  double film_thickness = 168e-6;  ///< h0 [m], the total film between the surfaces (Eq. 6)
  double surface_tension = 0.021;  ///< sigma [N/m]: Ca (Eq. 1) and the capillary effect
  double density = 970.0;          ///< rho_f [kg/m^3], recorded, not used by the DEM model
};

/// The model switches of `[model]` (docs/case-file.md).
struct Model {
  ContactLaw contact = ContactLaw::hertz;
  Damping damping = Damping::liggghts;
  Lubrication lubrication = Lubrication::davis;
  MinSeparation min_separation = MinSeparation::glass_transition;
  double glass_transition_pressure = 9e6;  ///< P_gt [Pa] (Eq. 7); seed's best fit, smooth steel
  double roughness = 1e-6;                 ///< Ra [m], the constant h_min
  /// contact = "kuwabara-kono": the impact speed at which its dissipation realises e_dry [m/s]
  /// (its restitution falls with speed as 1 - e ~ v^{1/5}: e_dry holds at this speed only).
  double kuwabara_kono_speed = 0.2;
  /// Radius of the liquid domain for `lubrication = "truncated"` (the SPH cross-check) [m].
  std::optional<double> domain_radius;
  /// Optional stop at this time after film contact [s] (the seed's DEM used 0.2 s). Unset: the
  /// model's own outcome, however long the exit takes (see README, "time limit").
  std::optional<double> time_limit;
  Effects effects;  ///< `[model.effects]`, all off by default
};

/// Settings of the fixed-step DEM integrator (seed section III.D defaults).
struct DemSettings {
  double dt = 1e-8;                        ///< time step [s]
  long stride = 1000;                      ///< output every `stride` steps
  DemReadout readout = DemReadout::paper;  ///< how the outcome is read (see dem/dem.hpp)
  DemScheme scheme = DemScheme::plain;
  double t_end = 0.2;  ///< stop after this time from film contact [s]
};

/// Numerical settings of the solvers.
struct SolverSettings {
  double rtol = 1e-12;  ///< CVODE relative tolerance; absolute tolerances are scaled from it
  /// CVODE's step budget per phase (CVodeSetMaxNumSteps); past it the solve fails with CVODE's
  /// diagnosis. A normal collision takes a few thousand steps.
  long max_steps = 1000000;
  DemSettings dem;
};

struct Case {
  std::string name = "stainless-steel-smooth";  ///< preset name or file it came from
  Sphere striker;                               ///< sphere i, dry, moving at v0
  Sphere target;                                ///< sphere j, wetted, at rest
  double restitution_dry = 0.90;                ///< e_dry of the pair [-], in (0, 1]
  Liquid liquid;
  Model model;
  SolverSettings solver;
};

/// Validates every field; throws InputError naming the field, its value and the allowed range.
/// The checks by concern, in this order: materials (spheres, liquid), model switches, effects,
/// solver settings.
void validate(const Case& c);
void validate_materials(const Case& c);
void validate_model(const Case& c);
void validate_effects(const Case& c);
void validate_solver(const Case& c);

// Derived quantities: functions, never cached (docs/model.md).
double mass(const Sphere& s);                       ///< m = rho 4/3 pi r^3 [kg]
double reduced_radius(const Case& c);               ///< r* = r_i r_j / (r_i + r_j) [m]
double reduced_mass(const Case& c);                 ///< m* = m_i m_j / (m_i + m_j) [kg]
double effective_modulus(const Case& c);            ///< Y*: 1/Y* = sum (1 - nu^2)/E [Pa]
double stokes_number(const Case& c, double v0);     ///< St = m* v0 / (6 pi mu r*^2), Eq. 2
double impact_speed(const Case& c, double St);      ///< inverse of stokes_number
double capillary_number(const Case& c, double v0);  ///< Ca = 3 mu v0 r* / (sigma h0), Eq. 1

/// The elastic Hertz overlap at which a dry impact at v0 stops (Johnson 1985, Sec. 11.4):
/// (1/2) m* v0^2 = (8/15) Y* sqrt(r*) delta^(5/2), delta_max = (15 m* v0^2 / (16 Y* sqrt(r*)))^(2/5) [m].
/// The film only slows the sphere, so a wet impact's overlap is at most this.
double hertz_max_overlap(const Case& c, double v0);
/// The elastic Hertz contact time of a dry impact at v0 (Johnson 1985, Eq. 11.24):
/// t_c = 2.868 (m*^2 / (r* Y*^2 v0))^(1/5) [s]; a wet impact's contact is slower, so longer.
double hertz_contact_time(const Case& c, double v0);

/// The overlap allowed against r* (Hertz's small-strain contact): 5 %, a contact radius of 22 % of r*.
inline constexpr double max_overlap_fraction = 0.05;
/// Refuses an impact speed the model does not hold for: outside 1e-6 to 100 m/s (a creeping
/// approach to the elastic limit of hard steels), or fast enough that the Hertz overlap would pass
/// max_overlap_fraction of r*. `what` names the input ("--v0 = 3", "--St = 1e12 (v0 = 4e9 m/s)").
void validate_impact_speed(const Case& c, double v0, const std::string& what);

}  // namespace pendular
