#pragma once
/// Calibration of the Hertz damping ratio beta so that the realised dry restitution equals e_dry.

#include "src/case.hpp"

namespace pendular {

/// Realised restitution of a dry Hertz collision with damping ratio beta (<= 0), with the force
/// clipped at zero (`limited`) or not. The model is scale-free: with delta = L x, t = T tau,
/// L/T = v_impact, it reads x'' = -x^{3/2} - sqrt(5) |beta| x^{1/4} x', x(0) = 0, x'(0) = 1
/// (from seed Eq. 5 with k_n, S_n, gamma_n of LIGGGHTS), so the restitution does not depend
/// on the impact speed, the masses or the moduli. Integrated with GSL's rk8pd to 1e-14 in the
/// smooth contact coordinates of ContactFrame (collision_model.hpp).
double realised_restitution(double beta, bool limited);

/// beta with realised_restitution(beta, limited = true) = e_dry, by GSL Brent root finding
/// to 1e-13 in e. Memoised per e_dry. Throws NumericalError if GSL fails.
double limited_beta(double e_dry);

/// Realised restitution of a dry Kuwabara-Kono collision (src/kernels/contact.hpp). Scale-free in
/// the Hertz scales of the impact speed v (T = (m* / (K sqrt v))^{2/5}, L = v T):
/// x'' = -x^{3/2} - b x^{1/2} x', b = (3/2) A / T, so e depends on A v^{1/5} alone; the force
/// clipped at zero (`limited`) or not. Integrated as realised_restitution is.
double kuwabara_kono_restitution(double b, bool limited);

/// The dissipative constant A [s] of the Kuwabara-Kono contact that realises e_dry at the impact
/// speed whose Hertz time is `hertz_time` [s]: b with kuwabara_kono_restitution(b) = e_dry by GSL
/// Brent root finding to 1e-13 in e, A = (2/3) b T. Memoised per (e_dry, limited).
double kuwabara_kono_dissipation(double e_dry, bool limited, double hertz_time);

/// The dry restitution of the case's contact law at impact speed `speed` [m/s]: e_dry for Hertz
/// (LIGGGHTS' damping realises it at every speed) and the instantaneous rebound, e_dry(v) with the
/// edry-velocity effect (which the Hertz damping is calibrated to realise); the realised
/// restitution of the calibrated Kuwabara-Kono contact, which is e_dry at model.kuwabara_kono_speed.
double contact_restitution(const Case& c, double speed);

}  // namespace pendular
