#pragma once
/// Calibration of the Hertz damping ratio beta so that the realised dry restitution equals e_dry.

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

}  // namespace pendular
