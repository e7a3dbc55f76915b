#pragma once
/// pendular as a library: the stable entry for other people's C++ (installed with
/// `cmake --install`, found with `find_package(pendular CONFIG REQUIRED)`, linked as
/// `pendular::pendular`). It needs nothing but the C++20 standard library to compile against.
///
/// Everything here gives the same numbers, to the last bit, as the `pendular` program with the
/// same case and options, and refuses the same input with the same message:
///
///     #include <pendular/pendular.hpp>
///
///     const pendular::api::Case c = pendular::api::Case::preset("stainless-steel-smooth");
///     const pendular::api::Collision r = pendular::api::collide(c, pendular::api::Impact::speed(0.205));
///     // r.e == 0.39200..., r.outcome == "rebound", as `pendular collide --preset ... --v0 0.205`
///
/// Errors: pendular::InputError (bad input; the message names the field, its value and the
/// allowed range) and pendular::NumericalError (a solver failed; the message is its diagnosis),
/// both std::runtime_error. The functions are safe to call from several threads at once on
/// different or the same (immutable) cases.
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "pendular/errors.hpp"

namespace pendular::api {

/// The library's version and source revision, as `pendular --version` prints them.
std::string version();

/// The names of the built-in presets (the seed paper's Table I; `pendular presets`).
std::vector<std::string> preset_names();

/// A validated case: the spheres, the film, the model's switches and the solvers' settings
/// (docs/case-file.md). Immutable; copies are cheap and share their data.
class Case {
 public:
  /// The built-in default case (what the program uses without --case or --preset).
  Case();
  /// A built-in preset; InputError names an unknown one and lists the allowed names.
  static Case preset(const std::string& name);
  /// A TOML case file (docs/case-file.md); InputError names the file, the key and its range.
  static Case from_file(const std::string& path);
  /// The general form of the program's --preset / --case / --set: the preset or the case file
  /// (not both; both empty: the default case), then each `table.key=value` in order.
  static Case load(const std::string& preset, const std::string& file, const std::vector<std::string>& sets);

  /// A new case with one key changed, exactly as `--set key=value` (the same keys, the same
  /// parsing of `value`, the same validation); this case is unchanged.
  [[nodiscard]] Case set(const std::string& key, const std::string& value) const;

  [[nodiscard]] std::string name() const;
  /// The whole case as JSON text, with the case file's table and key names.
  [[nodiscard]] std::string json() const;
  /// St = m* v0 / (6 pi mu r*^2) (seed Eq. 2) at impact speed v0 [m/s].
  [[nodiscard]] double stokes_number(double v0) const;
  /// The impact speed [m/s] that gives Stokes number St.
  [[nodiscard]] double impact_speed(double St) const;

  struct Data;  ///< the implementation's case and where it came from
  [[nodiscard]] const Data& data() const { return *data_; }

 private:
  explicit Case(std::shared_ptr<const Data> data);
  std::shared_ptr<const Data> data_;
};

/// Which integrator solves a collision (docs/reference-solver.md, docs/dem.md).
enum class Solver {
  reference,    ///< CVODE with every switch of the physics located as a root (about 1e-10 in e)
  closed_form,  ///< the exact quadrature, for the cases it covers
  dem,          ///< the fixed-step DEM (LIGGGHTS' velocity Verlet)
};
/// "reference" | "closed-form" | "dem"; InputError naming --solver otherwise.
Solver parse_solver(const std::string& name);

/// The DEM's options (the program's --dt, --stride, --readout, --scheme); an unset one keeps the
/// case's [solver] value. Given with another solver than dem, they are refused.
struct DemOptions {
  std::optional<double> dt;            ///< time step [s]
  std::optional<long> stride;          ///< output stride [steps]
  std::optional<std::string> readout;  ///< "paper" | "film-exit"
  std::optional<std::string> scheme;   ///< "plain" | "event-aware"
};

/// The impact as a Stokes number or as a speed [m/s] (the program's --St / --v0).
struct Impact {
  enum class Given { St, v0 };
  Given given = Given::v0;
  double value = 0.0;
  static Impact stokes(double St) { return {Given::St, St}; }
  static Impact speed(double v0) { return {Given::v0, v0}; }
};

/// One event of a collision (film contact, switch-off, solid contact, maximum overlap, contact
/// end, switch-on, separation, ...): its name, the time after film contact [s], the gap [m]
/// (negative: overlap) and the approach speed -dh/dt [m/s].
struct Event {
  std::string name;
  double t = 0.0, h = 0.0, v = 0.0;
};

/// The solver's statistics (CVODE's counters, or the DEM's steps).
struct Statistics {
  long steps = 0, rhs_evals = 0, root_evals = 0, error_test_failures = 0;
  long nonlinear_iterations = 0, nonlinear_convergence_failures = 0, restarts = 0;
  double rtol = 0.0;  ///< the relative tolerance it ran at (NaN for the DEM, 0 for the closed form)
};

/// What one collision gives: the same quantities as `pendular collide --json`.
struct Collision {
  double St = 0.0, Ca = 0.0, v0 = 0.0;                 ///< Stokes and capillary numbers, impact speed [m/s]
  double e = 0.0;                                      ///< wet restitution (0 when agglomerated)
  std::string outcome;                                 ///< "rebound" | "agglomerated"
  double v_striker_final = 0.0, v_target_final = 0.0;  ///< [m/s]
  double t_final = 0.0;                                ///< [s] after film contact
  double contact_duration = 0.0, max_overlap = 0.0, closest_gap = 0.0;  ///< [s], [m], [m]
  /// e when it rebounds, else minus the missing distance to h0 over h0 (continuous at St_c).
  double signed_outcome = 0.0;
  double energy_residual = 0.0;  ///< (KE lost - viscous work - contact work) / KE0
  std::vector<Event> events;
  Statistics stats;
};

/// One collision. InputError for an impact outside the model's range, a solver that cannot run
/// the case (the reason) or a DEM step that does not resolve the contact; NumericalError if the
/// solver fails.
Collision collide(const Case& c, Impact impact, Solver solver = Solver::reference, const DemOptions& dem = {});

/// `collide`'s result as the JSON object `pendular collide --json` prints (with the case, the
/// solver and the build).
std::string collide_json(const Case& c, Impact impact, Solver solver = Solver::reference, const DemOptions& dem = {});

/// Collisions at each Stokes number or impact speed of `values` (the rows of `pendular table`),
/// in order. Refuses what the machine's memory could not hold, before solving.
std::vector<Collision> table(const Case& c, const std::vector<double>& values, Impact::Given given,
                             Solver solver = Solver::reference, const DemOptions& dem = {});

/// The critical Stokes number: below it the spheres stick (GSL Brent on the signed outcome).
struct Critical {
  double St_c = 0.0, v0_c = 0.0;  ///< and the impact speed there [m/s]
  int solves = 0, iterations = 0;
  double bracket_lo = 0.0, bracket_hi = 0.0;  ///< the St bracket Brent started from
  double rel_tol = 0.0;
};
/// rel_tol in [1e-15, 1e-2] (the program's --rel-tol).
Critical critical(const Case& c, Solver solver = Solver::reference, double rel_tol = 1e-11, const DemOptions& dem = {});

}  // namespace pendular::api
