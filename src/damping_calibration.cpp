#include "src/damping_calibration.hpp"

#include <cmath>
#include <map>
#include <memory>
#include <mutex>

#include <fmt/format.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_odeiv2.h>

#include "pendular/errors.hpp"
#include "src/gsl_raii.hpp"
#include "src/kernels/contact.hpp"
#include "src/kernels/effects.hpp"

namespace pendular {
namespace {

struct DryParams {
  double damping;  ///< Hertz: sqrt(5) |beta|; Kuwabara-Kono: b
  int power;       ///< the damping term is damping q^power x' (Hertz: x^{1/4} x', Kuwabara-Kono: x^{1/2} x')
};

/// Dimensionless dry Hertz contact in the smooth coordinates of ContactFrame (L = T = 1):
/// y = (q, x'), x = q^4, dtau/dsigma = q^3/(q^3 + 1), dq/dsigma = x'/(4 (q^3 + 1)), and the
/// force x^{3/2} + c x^{1/4} x' = q^6 + c q x' (Kuwabara-Kono: + c x^{1/2} x' = q^6 + c q^2 x') is
/// a polynomial, smooth at both ends.
int dry_rhs(double /*sigma*/, const double y[], double dydt[], void* params) {
  const auto* p = static_cast<const DryParams*>(params);
  const double q = y[0];
  const double r3 = std::abs(q) * q * q;
  const double blend = 1.0 / (r3 + 1.0);
  // Unclipped: the clipped contact ends where this reaches zero (located by `ended` below).
  const double damping = p->power == 1 ? q : q * q;
  const double force = q > 0.0 ? q * q * q * q * q * q + p->damping * damping * y[1] : 0.0;
  dydt[0] = 0.25 * y[1] * blend;
  dydt[1] = -force * r3 * blend;
  return GSL_SUCCESS;
}

struct DriverDeleter {
  void operator()(gsl_odeiv2_driver* d) const noexcept { gsl_odeiv2_driver_free(d); }
};

/// The dry contact of `params` from x' = 1 to its end (q back to 0, or the clipped force back to 0);
/// returns the realised restitution.
double dry_restitution(DryParams params, bool limited) {
  gsl_set_error_handler_off();
  gsl_odeiv2_system sys{dry_rhs, nullptr, 2, &params};
  std::unique_ptr<gsl_odeiv2_driver, DriverDeleter> driver(
      gsl_odeiv2_driver_alloc_y_new(&sys, gsl_odeiv2_step_rk8pd, 1e-4, 1e-14, 1e-14));
  if (!driver) throw NumericalError("gsl_odeiv2_driver_alloc_y_new failed");
  // March in small output intervals until the contact ends (q back to 0, or the clipped force
  // back to 0: F/q = q^5 + c x' <= 0), then locate the end by bisection on a restarted driver;
  // the speed after the end is constant in the clipped mode.
  double y[2] = {0.0, 1.0};
  double tau = 0.0;
  const double dtau = 1e-2;
  auto ended = [&](const double* s) {  // F / q^power = q^(6 - power) + c x' <= 0
    if (s[0] <= 0.0) return true;
    const double elastic = params.power == 1 ? s[0] * s[0] * s[0] * s[0] * s[0] : s[0] * s[0] * s[0] * s[0];
    return limited && elastic + params.damping * s[1] <= 0.0;
  };
  for (int i = 0; i < 100000; ++i) {
    double trial[2] = {y[0], y[1]};
    double t = tau;
    gsl::check(gsl_odeiv2_driver_apply(driver.get(), &t, tau + dtau, trial), "dry Hertz contact");
    if (i > 0 && ended(trial)) {
      // Bisection on the end of contact inside [tau, tau + dtau].
      double lo = 0.0, hi = dtau;
      double end_state[2] = {trial[0], trial[1]};
      for (int k = 0; k < 60; ++k) {
        const double mid = 0.5 * (lo + hi);
        double s[2] = {y[0], y[1]};
        double ts = tau;
        gsl_odeiv2_driver_reset(driver.get());
        gsl::check(gsl_odeiv2_driver_apply(driver.get(), &ts, tau + mid, s), "dry Hertz contact");
        if (ended(s)) {
          hi = mid;
          end_state[0] = s[0];
          end_state[1] = s[1];
        } else {
          lo = mid;
        }
      }
      return -end_state[1];
    }
    y[0] = trial[0];
    y[1] = trial[1];
    tau = t;
  }
  throw NumericalError("dry Hertz contact did not end within 1000 contact time units");
}

}  // namespace

double realised_restitution(double beta, bool limited) {
  return dry_restitution(DryParams{std::sqrt(5.0) * std::abs(beta), 1}, limited);
}

double kuwabara_kono_restitution(double b, bool limited) { return dry_restitution(DryParams{b, 2}, limited); }

double kuwabara_kono_dissipation(double e_dry, bool limited, double hertz_time) {
  static std::mutex mutex;
  static std::map<std::pair<double, bool>, double> cache;
  double b = 0.0;
  {
    std::lock_guard lock(mutex);
    if (auto it = cache.find({e_dry, limited}); it != cache.end()) b = it->second;
  }
  if (b == 0.0 && e_dry < 1.0) {
    double hi = 1e-3;  // e ~ 1 - 1.15 b: restitution above e_dry here unless e_dry is within 1e-3 of 1
    while (kuwabara_kono_restitution(hi, limited) < e_dry && hi > 1e-12) hi *= 0.1;
    double lo = 1.0;
    while (kuwabara_kono_restitution(lo, limited) > e_dry) {
      lo *= 2.0;
      if (lo > 1e4) throw NumericalError(fmt::format("kuwabara-kono: no dissipation realises e_dry = {}", e_dry));
    }
    b = gsl::brent_root([&](double x) { return kuwabara_kono_restitution(x, limited) - e_dry; }, hi, lo, 1e-15, 1e-14,
                        "kuwabara-kono calibration");
    std::lock_guard lock(mutex);
    cache.emplace(std::make_pair(e_dry, limited), b);
  }
  return 2.0 / 3.0 * b * hertz_time;
}

double contact_restitution(const Case& c, double speed) {
  const Effects& e = c.model.effects;
  if (e.edry_velocity > 0.0) {  // validate() keeps it off the Kuwabara-Kono law
    return kernels::restitution_at_speed(c.restitution_dry, e.edry_velocity, e.edry_reference_speed, speed);
  }
  if (c.model.contact != ContactLaw::kuwabara_kono) return c.restitution_dry;
  const double K = 4.0 / 3.0 * effective_modulus(c) * std::sqrt(reduced_radius(c));
  auto hertz_time = [&](double v) { return std::pow(reduced_mass(c) / (K * std::sqrt(v)), 0.4); };
  const bool limited = c.model.damping == Damping::limited;
  const double A = kuwabara_kono_dissipation(c.restitution_dry, limited, hertz_time(c.model.kuwabara_kono_speed));
  return kuwabara_kono_restitution(1.5 * A / hertz_time(speed), limited);
}

double limited_beta(double e_dry) {
  static std::mutex mutex;
  static std::map<double, double> cache;
  {
    std::lock_guard lock(mutex);
    if (auto it = cache.find(e_dry); it != cache.end()) return it->second;
  }
  if (e_dry >= 1.0) return 0.0;
  // Clipping raises the restitution, so |beta| must exceed the unclipped value: bracket
  // between it and a value that damps enough (expanded until the sign changes).
  const double hi = kernels::liggghts_beta(e_dry);  // realised restitution > e_dry here
  // near e_dry = 1 clipping gains only ~0.2 (1 - e)^2, below the dimensionless solve's accuracy
  if (realised_restitution(hi, true) - e_dry <= 1e-13) return hi;
  double lo = 2.0 * hi - 0.5;
  while (realised_restitution(lo, true) > e_dry) {
    lo *= 2.0;
    if (lo < -1e3) {
      throw NumericalError(fmt::format("limited damping: no beta realises e_dry = {}", e_dry));
    }
  }
  const double beta = gsl::brent_root([e_dry](double b) { return realised_restitution(b, true) - e_dry; }, lo, hi,
                                      1e-15, 1e-14, "limited damping calibration");
  std::lock_guard lock(mutex);
  cache.emplace(e_dry, beta);
  return beta;
}

}  // namespace pendular
