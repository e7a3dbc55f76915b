#include "reference/compressible_film.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include <cvode/cvode.h>
#include <fmt/format.h>
#include <nvector/nvector_serial.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include "pendular/errors.hpp"
#include "reference/cvode_counters.hpp"
#include "reference/sundials_raii.hpp"

namespace pendular {
namespace {

using std::numbers::pi;

/// The film's grid and the right-hand side of its mass balance and of the pair's motion. State:
/// u_i = rho_i h_i / rho0 [m] of the N cells, then H [m] and V [m/s] (approach speed).
class FilmEquations {
 public:
  explicit FilmEquations(const CompressibleFilmSpec& s) : s_(s), n_(s.cells) {
    const double dr = s.domain_radius / n_;
    for (int i = 0; i < n_; ++i) {
      centre_.push_back((i + 0.5) * dr);
      area_.push_back(pi * dr * dr * ((i + 1.0) * (i + 1.0) - 1.0 * i * i));
      profile_centre_.push_back(gap_profile(centre_.back()));
    }
    for (int k = 0; k <= n_; ++k) {
      face_.push_back(k * dr);
      profile_face_.push_back(gap_profile(face_.back()));
    }
    ratio_.resize(n_);  // sized here: the right-hand side, called from CVODE, must not allocate
    p_.resize(n_);
  }
  [[nodiscard]] int size() const { return n_ + 2; }

  /// Tait's pressure of the density ratio x, not below the cavitation floor.
  [[nodiscard]] double pressure(double x) const {
    const double y = std::max(x, 0.0), y2 = y * y;
    return std::max(s_.stiffness * (y2 * y2 * y2 * y - 1.0), s_.cavitation_pressure);
  }
  /// Its inverse for p > -B.
  [[nodiscard]] double density_ratio(double p) const { return std::pow(1.0 + p / s_.stiffness, 1.0 / 7.0); }

  /// The initial state: the gap h0 closing at v0, the film at rest (p = 0) or in the
  /// incompressible Reynolds film of that approach, dp/dr = -6 mu v0 r / h^3 with p(R_d) = 0
  /// (integrated inwards by the trapezoidal rule, 20 steps a cell), its density by Tait.
  [[nodiscard]] std::vector<double> initial_state(double v0) const {
    const double h0 = s_.film_thickness;
    std::vector<double> p(n_, 0.0);
    if (s_.lubrication_start) {
      auto slope = [&](double r) {
        const double h = h0 + gap_profile(r);
        return 6.0 * s_.viscosity * v0 * r / (h * h * h);
      };
      double pr = 0.0, r = s_.domain_radius;
      for (int i = n_ - 1; i >= 0; --i) {
        const int steps = i == n_ - 1 ? 10 : 20;
        const double step = (r - centre_[i]) / steps;
        for (int k = 0; k < steps; ++k) pr += 0.5 * step * (slope(r - k * step) + slope(r - (k + 1) * step));
        r = centre_[i];
        p[i] = pr;
      }
    }
    std::vector<double> y(size());
    for (int i = 0; i < n_; ++i) y[i] = density_ratio(p[i]) * (h0 + profile_centre_[i]);
    y[n_] = h0;
    y[n_ + 1] = v0;
    return y;
  }

  /// dy/dt; false if a gap is not positive (the step is retried shorter).
  bool rhs(const double* y, double* dy) const {
    const double H = y[n_], V = y[n_ + 1];
    pressures(y);
    double force = 0.0;
    double flux_in = 0.0;  // mass flow /rho0 through the cell's inner face, outwards [m^3/s]
    for (int i = 0; i < n_; ++i) {
      const double h_face = H + profile_face_[i + 1];
      if (!(h_face > 0.0) || !(H + profile_centre_[i] > 0.0)) return false;
      double flux_out;
      if (i + 1 < n_) {
        const double rho = 0.5 * (ratio_[i] + ratio_[i + 1]);
        flux_out = -2.0 * pi * face_[i + 1] * rho * h_face * h_face * h_face / (12.0 * s_.viscosity) *
                   (p_[i + 1] - p_[i]) / (centre_[i + 1] - centre_[i]);
      } else {  // the reservoir at R_d: p = 0, rho0
        const double rho = 0.5 * (ratio_[i] + 1.0);
        flux_out = -2.0 * pi * face_[n_] * rho * h_face * h_face * h_face / (12.0 * s_.viscosity) * (0.0 - p_[i]) /
                   (face_[n_] - centre_[i]);
      }
      dy[i] = (flux_in - flux_out) / area_[i];
      flux_in = flux_out;
      force += p_[i] * area_[i];
    }
    dy[n_] = -V;
    dy[n_ + 1] = -force / s_.reduced_mass;
    return true;
  }

  /// The cells' density ratios and pressures of state y (kept for the caller).
  void pressures(const double* y) const {
    for (int i = 0; i < n_; ++i) {
      ratio_[i] = y[i] / (y[n_] + profile_centre_[i]);
      p_[i] = pressure(ratio_[i]);
    }
  }
  [[nodiscard]] const std::vector<double>& last_pressures() const { return p_; }
  [[nodiscard]] const std::vector<double>& last_ratios() const { return ratio_; }

 private:
  /// The surfaces' gap above H at radius r: the sum of R - sqrt(R^2 - r^2) (a plane: 0), or
  /// r^2 / (2 r*).
  [[nodiscard]] double gap_profile(double r) const {
    auto cap = [r](double R) { return std::isinf(R) ? 0.0 : R - std::sqrt(R * R - r * r); };
    if (s_.exact_profile) return cap(s_.radius) + cap(s_.other_radius);
    const double inverse = 1.0 / s_.radius + (std::isinf(s_.other_radius) ? 0.0 : 1.0 / s_.other_radius);
    return 0.5 * r * r * inverse;
  }

  const CompressibleFilmSpec& s_;
  int n_;
  std::vector<double> centre_, area_, profile_centre_, face_, profile_face_;
  mutable std::vector<double> ratio_, p_;
};

struct Callbacks {
  const FilmEquations* film;
  double contact_gap, exit_gap;
  std::string last_error;
};

int rhs_callback(realtype /*t*/, N_Vector y, N_Vector ydot, void* data) {
  const auto* c = static_cast<Callbacks*>(data);
  return c->film->rhs(N_VGetArrayPointer(y), N_VGetArrayPointer(ydot)) ? 0 : 1;  // 1: recoverable
}

/// g0: the contact gap reached; g1: the exit gap (watched rising); g2: the closest approach (V = 0).
int root_callback(realtype /*t*/, N_Vector y, realtype* g, void* data) {
  const auto* c = static_cast<Callbacks*>(data);
  const double* v = N_VGetArrayPointer(y);
  const int n = c->film->size() - 2;
  g[0] = v[n] - c->contact_gap;
  g[1] = v[n] - c->exit_gap;
  g[2] = v[n + 1];
  return 0;
}

void error_callback(int /*code*/, const char* module, const char* function, char* msg, void* data) {
  auto* c = static_cast<Callbacks*>(data);
  try {
    c->last_error = std::string(module) + "::" + function + ": " + msg;
  } catch (...) {  // never throw through CVODE
  }
}

void validate(const CompressibleFilmSpec& s, double v0) {
  auto positive = [](const char* name, double x) {
    if (!(x > 0.0) || !std::isfinite(x)) {
      throw InputError(fmt::format("compressible film: {} = {} is out of range; allowed: > 0", name, x));
    }
  };
  positive("radius", s.radius);
  if (!(s.other_radius > 0.0)) {
    throw InputError(fmt::format("compressible film: other_radius = {} is out of range; allowed: > 0 (inf: a plane)",
                                 s.other_radius));
  }
  positive("reduced_mass", s.reduced_mass);
  positive("viscosity", s.viscosity);
  positive("stiffness", s.stiffness);
  positive("domain_radius", s.domain_radius);
  positive("film_thickness", s.film_thickness);
  positive("contact_gap", s.contact_gap);
  positive("v0", v0);
  positive("rtol", s.rtol);
  if (s.domain_radius >= std::min(s.radius, s.other_radius)) {
    throw InputError(
        fmt::format("compressible film: domain_radius = {} is out of range; allowed: below the smaller radius {}",
                    s.domain_radius, std::min(s.radius, s.other_radius)));
  }
  if (s.contact_gap >= s.film_thickness) {
    throw InputError(
        fmt::format("compressible film: contact_gap = {} is out of range; allowed: below the film thickness {}",
                    s.contact_gap, s.film_thickness));
  }
  if (s.cells < 10 || s.cells > 2000) {
    throw InputError(fmt::format("compressible film: cells = {} is out of range; allowed: 10 to 2000", s.cells));
  }
  if (!(s.cavitation_pressure <= 0.0)) {
    throw InputError(fmt::format(
        "compressible film: cavitation_pressure = {} is out of range; allowed: at most 0 (gauge; -inf: none)",
        s.cavitation_pressure));
  }
  if (!(s.end_time > 0.0)) {
    throw InputError(fmt::format("compressible film: end_time = {} is out of range; allowed: > 0", s.end_time));
  }
}

}  // namespace

CompressibleFilmSpec compressible_film_of(const Case& c, double stiffness) {
  if (!c.model.domain_radius) {
    throw InputError(
        "compressible film: model.domain_radius is not set; allowed: a radius below the spheres' (the film's "
        "edge, where p = 0)");
  }
  CompressibleFilmSpec s;
  s.radius = c.striker.radius;
  s.other_radius = c.target.radius;
  s.reduced_mass = reduced_mass(c);
  s.viscosity = c.liquid.viscosity;
  s.stiffness = stiffness;
  s.domain_radius = *c.model.domain_radius;
  s.film_thickness = c.liquid.film_thickness;
  return s;
}

CompressibleFilmResult solve_compressible_film(const CompressibleFilmSpec& spec, double v0) {
  validate(spec, v0);
  const FilmEquations film(spec);
  const int n = film.size();
  const double h0 = spec.film_thickness, arrest = 1e-3 * v0, arrest_time = 0.1 * h0 / v0;
  Callbacks callbacks{&film, spec.contact_gap, h0, {}};
  // declaration order: destroyed in reverse, CVODE memory before the vectors and the context
  sundials::Context ctx;
  sundials::NVectorPtr y(sundials::check_ptr(N_VNew_Serial(n, ctx), "N_VNew_Serial"));
  sundials::NVectorPtr atol(sundials::check_ptr(N_VNew_Serial(n, ctx), "N_VNew_Serial"));
  sundials::MatrixPtr jacobian(sundials::check_ptr(SUNDenseMatrix(n, n, ctx), "SUNDenseMatrix"));
  sundials::LinearSolverPtr linear(
      sundials::check_ptr(SUNLinSol_Dense(y.get(), jacobian.get(), ctx), "SUNLinSol_Dense"));
  sundials::CvodeMem mem(sundials::check_ptr(CVodeCreate(CV_BDF, ctx), "CVodeCreate"));
  const std::vector<double> y0 = film.initial_state(v0);
  std::copy(y0.begin(), y0.end(), N_VGetArrayPointer(y.get()));
  // absolute tolerances: the film's column and the gap far below a nanometre, the speed 1e-9 v0
  double* a = N_VGetArrayPointer(atol.get());
  std::fill(a, a + n - 1, 1e-3 * spec.rtol * h0);
  a[n - 1] = 1e-9 * v0;
  void* m = mem.get();
  sundials::check(CVodeSetErrHandlerFn(m, error_callback, &callbacks), "CVodeSetErrHandlerFn");
  sundials::check(CVodeInit(m, rhs_callback, 0.0, y.get()), "CVodeInit");
  sundials::check(CVodeSetUserData(m, &callbacks), "CVodeSetUserData");
  sundials::check(CVodeSVtolerances(m, spec.rtol, atol.get()), "CVodeSVtolerances");
  sundials::check(CVodeSetLinearSolver(m, linear.get(), jacobian.get()), "CVodeSetLinearSolver");
  sundials::check(CVodeSetMaxNumSteps(m, 1000000), "CVodeSetMaxNumSteps");
  // without an end time, 1000 film crossings h0 / v0 (a pair parting at the arrest speed is back
  // at h0 by then)
  const double end_time = std::isfinite(spec.end_time) ? spec.end_time : 1000.0 * h0 / v0;
  sundials::check(CVodeSetStopTime(m, end_time), "CVodeSetStopTime");
  sundials::check(CVodeSetInitStep(m, 1e-6 * h0 / v0), "CVodeSetInitStep");
  sundials::check(CVodeRootInit(m, 3, root_callback), "CVodeRootInit");
  int directions[3] = {-1, +1, -1};
  sundials::check(CVodeSetRootDirection(m, directions), "CVodeSetRootDirection");

  CompressibleFilmResult out;
  out.closest_gap = h0;
  bool separating = false;
  double slow_since = std::numeric_limits<double>::quiet_NaN();
  const double* state = N_VGetArrayPointer(y.get());
  double t = 0.0;
  auto finish = [&](const std::string& outcome) {
    out.outcome = outcome;
    out.end_time = t;
    sundials::add_counters(m, out.stats);
    return out;
  };
  while (true) {
    const int flag = CVode(m, end_time, y.get(), &t, CV_ONE_STEP);
    sundials::check(flag, "CVode (compressible film)", callbacks.last_error);
    const double H = state[n - 2], V = state[n - 1];
    if (!separating) {
      film.pressures(state);
      const std::vector<double>& p = film.last_pressures();
      const auto top = std::max_element(p.begin(), p.end());
      if (*top > out.peak_pressure) {
        out.peak_pressure = *top;
        out.peak_density_ratio = film.last_ratios()[static_cast<std::size_t>(top - p.begin())];
      }
    }
    if (H < out.closest_gap) {
      out.closest_gap = H;
      out.closest_time = t;
    }
    out.peak_recoil_speed = std::max(out.peak_recoil_speed, -V);
    if (-V > arrest) separating = true;  // before the roots: the exit may come in the step it parts
    if (flag == CV_ROOT_RETURN) {
      int found[3] = {0, 0, 0};
      sundials::check(CVodeGetRootInfo(m, found), "CVodeGetRootInfo");
      if (found[0] != 0) {
        out.contact_speed = V;
        return finish("contact");
      }
      if (found[1] != 0 && separating) {
        out.e = -V / v0;
        return finish("rebound");
      }
    }
    if (std::abs(V) > arrest) {
      slow_since = std::numeric_limits<double>::quiet_NaN();
    } else if (std::isnan(slow_since)) {
      slow_since = t;
    }
    if ((separating && -V <= arrest) || t - slow_since >= arrest_time) return finish("agglomerated");
    if (flag == CV_TSTOP_RETURN || t >= end_time) return finish("time limit");
  }
}

}  // namespace pendular
