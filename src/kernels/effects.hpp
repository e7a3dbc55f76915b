#pragma once
/// Kernels of the candidate effects of the discrepancy workflow (docs/model.md,
/// "Effects"). Each is off at strength 0, where the model is the
/// baseline exactly (the collision model does not call them then).
#include <algorithm>
#include <cmath>
#include <numbers>

namespace pendular::kernels {

/// `ehd`: the gap at which elastohydrodynamic deformation sets in, Davis, Serayssol & Hinch
/// (1986, J. Fluid Mech. 163, 479): h_e = x0 eps^{2/5} with eps = 4 theta mu v r*^{3/2} / x0^{5/2}
/// and theta = 1 / (pi Y*), so h_e = (4 mu |v| / (pi Y*))^{2/5} r*^{3/5}, independent of x0.
/// The effect is the surrogate h_min = max(h_min, c_e h_e).
[[nodiscard]] inline double ehd_gap(double viscosity, double reduced_radius, double speed,
                                    double effective_modulus) noexcept {
  const double theta = 1.0 / (std::numbers::pi * effective_modulus);
  return std::pow(4.0 * theta * viscosity * std::abs(speed), 0.4) * std::pow(reduced_radius, 0.6);
}

/// `barus`: the gap where the Barus film (mu = mu0 exp(alpha p)) locks, h_B = sqrt(3 alpha mu0 r* |v|):
/// with the reduced pressure q = (1 - exp(-alpha p)) / alpha, which obeys the isoviscous Reynolds
/// equation (q = 3 mu0 r* v / H^2 for a rigid sphere), p diverges where alpha q = 1.
[[nodiscard]] inline double barus_gap(double viscosity, double reduced_radius, double speed, double alpha) noexcept {
  return std::sqrt(3.0 * alpha * viscosity * reduced_radius * std::abs(speed));
}

/// `barus`: the rigid-sphere Reynolds force of the Barus film (derived here; both checked against the numerical
/// integral of the pressure over the gap H = h + r^2/(2 r*) in tests/test_effects.cpp). With the reduced pressure q =
/// +-3 mu0 r* |v| / H^2:
///  - approach (v > 0, p > 0, mu grows): p = -ln(1 - h_B^2 / H^2) / alpha and, for h > h_B,
///      F = (2 pi r* / alpha) [h ln(1 - h_B^2 / h^2) + h_B ln((h + h_B) / (h - h_B))],
///    (2 pi r* / alpha) h_B ln 4 at h = h_B, the value it keeps below, where the film is off;
///  - separation (v < 0, tension, mu falls): p = -ln(1 + h_B^2 / H^2) / alpha and
///      F = -(2 pi r* / alpha) [2 h_B atan(h_B / h) - h ln(1 + h_B^2 / h^2)];
/// both tend to 6 pi mu0 r*^2 v / h as alpha -> 0 (series h (x^2 +- x^4 / 6 + x^6 / 15), x = h_B / h).
[[nodiscard]] inline double barus_force(double viscosity, double reduced_radius, double alpha, double gap,
                                        double speed) noexcept {
  const double hb = barus_gap(viscosity, reduced_radius, speed, alpha);
  const double scale = 2.0 * std::numbers::pi * reduced_radius / alpha;
  const double x = hb / gap;
  if (speed < 0.0) {
    if (x < 1e-3) {
      const double x2 = x * x;
      return -scale * gap * x2 * (1.0 - x2 / 6.0 + x2 * x2 / 15.0);
    }
    return -scale * (2.0 * hb * std::atan(x) - gap * std::log1p(x * x));
  }
  if (x < 1e-3) {
    const double x2 = x * x;
    return scale * gap * x2 * (1.0 + x2 / 6.0 + x2 * x2 / 15.0);
  }
  if (x >= 1.0) return scale * hb * std::log(4.0);
  return scale * (gap * std::log1p(-x * x) + hb * std::log((1.0 + x) / (1.0 - x)));
}

/// `cavitation`: the factor on the separating film's force when its tension is limited to p_c.
/// The Reynolds pressure -3 mu r* |v| / H^2, clipped at -p_c where H < h_c = sqrt(3 mu r* |v| / p_c),
/// integrates to F = 2 pi r* p_c (2 h_c - h), i.e. the unclipped
/// force times 1 - (1 - h / h_c)^2 for h < h_c, and 1 above.
[[nodiscard]] inline double cavitation_factor(double viscosity, double reduced_radius, double speed,
                                              double tension_limit, double gap) noexcept {
  const double hc = std::sqrt(3.0 * viscosity * reduced_radius * std::abs(speed) / tension_limit);
  if (gap >= hc) return 1.0;
  const double d = 1.0 - gap / hc;
  return 1.0 - d * d;
}

/// `shear-thinning` (outside the discrepancy workflow's catalogue on purpose: the hidden effect
/// its tests must not name): the film's viscosity falls with shear rate as Cross's (1965, J.
/// Colloid Sci. 20, 417) law with exponent 1, mu_eff = mu0 / (1 + tau gamma_dot), silicone oils
/// thinning above gamma_dot ~ 1 / tau. The rate is the squeeze film's wall shear rate where the
/// film carries its load, r = sqrt(2 r* h), whose local gap is H = h + r^2 / (2 r*) = 2 h: the
/// mean radial speed r v / (2 H) (volume balance of the Reynolds film) on a parabolic profile,
/// gamma_dot = 6 (r v / 2H) / H = (3/4) |v| sqrt(2 r* / h^3) (a one-rate estimate of a film whose
/// rate varies with r). The factor on the film's force.
[[nodiscard]] inline double shear_thinning_factor(double time_constant, double reduced_radius, double speed,
                                                  double gap) noexcept {
  const double h = std::max(gap, 1e-15);
  const double rate = 0.75 * std::abs(speed) * std::sqrt(2.0 * reduced_radius / (h * h * h));
  return 1.0 / (1.0 + time_constant * rate);
}

/// `liquid-inertia`: the fraction of the relative speed lost when the sphere enters the film and
/// sets the liquid of the wetted cap in motion, c_m rho_l pi r* h0^2 / m* (a phenomenological momentum balance; c_m =
/// O(1)). Clipped to [0, 1].
[[nodiscard]] inline double film_entry_loss(double coefficient, double liquid_density, double reduced_radius,
                                            double film_thickness, double reduced_mass) noexcept {
  const double loss =
      coefficient * liquid_density * std::numbers::pi * reduced_radius * film_thickness * film_thickness / reduced_mass;
  return std::clamp(loss, 0.0, 1.0);
}

/// `edry-velocity`: a dry restitution that falls with impact speed, the leading viscoelastic
/// (Kuwabara & Kono 1987; Ramirez et al. 1999, Phys. Rev. E 60, 4465) dependence 1 - e ~ v^{1/5}:
///   e_dry(v) = e_dry [1 - c_g (|v|^{1/5} - v_ref^{1/5})], clipped to (0, 1].
[[nodiscard]] inline double restitution_at_speed(double e_dry, double coefficient, double reference_speed,
                                                 double speed) noexcept {
  const double e = e_dry * (1.0 - coefficient * (std::pow(std::abs(speed), 0.2) - std::pow(reference_speed, 0.2)));
  return std::clamp(e, 1e-6, 1.0);
}

/// `capillary`, `bridge-stretch`: the volume of the liquid bridge, the film inside the wetted cap
/// of a sphere pressed into a film of thickness h0, V = c_V pi r* h0^2.
[[nodiscard]] inline double bridge_volume(double factor, double reduced_radius, double film_thickness) noexcept {
  return factor * std::numbers::pi * reduced_radius * film_thickness * film_thickness;
}

/// `capillary`: the distance at which the bridge breaks, Lian, Thornton & Adams (1993, J. Colloid
/// Interface Sci. 161, 138): S_c = (1 + theta / 2) V^{1/3}, theta in radians.
[[nodiscard]] inline double rupture_distance(double contact_angle, double volume) noexcept {
  return (1.0 + 0.5 * contact_angle) * std::cbrt(volume);
}

/// `capillary`: the bridge's attraction between spheres at surface separation S >= 0, Willett,
/// Adams, Johnson & Seville (2000, Langmuir 16, 9396), eq. 12 as quoted in a secondary source
/// (not checked against the paper here): F = 2 pi R gamma cos theta / (1 + 2.1 S+ + 10 S+^2),
/// S+ = (S / 2) sqrt(R / V), with R = 2 r* for unequal spheres (the convention of YADE's
/// capillary law). `strength` scales gamma cos theta (1: the liquid's own).
[[nodiscard]] inline double capillary_force(double strength, double surface_tension, double contact_angle,
                                            double reduced_radius, double volume, double separation) noexcept {
  const double R = 2.0 * reduced_radius;
  const double s = 0.5 * std::max(separation, 0.0) * std::sqrt(R / volume);
  return strength * 2.0 * std::numbers::pi * R * surface_tension * std::cos(contact_angle) /
         (1.0 + 2.1 * s + 10.0 * s * s);
}

/// `capillary` with `capillary-form = "rabinovich"`: the bridge's attraction of Rabinovich,
/// Esayanur & Moudgil (2005, Langmuir 21, 10992), as quoted in a secondary source:
///   F = 2 pi R gamma cos theta / (1 + H / (2 d_sp)) + 2 pi R gamma sin(alpha) sin(theta + alpha),
///   d_sp = (H / 2)(-1 + sqrt(1 + 2 V / (pi R H^2))),  alpha^2 = (H / R)(-1 + sqrt(1 + 2 V / (pi R H^2))),
/// written with k^2 = 2 V / (pi R) so that it holds down to H = 0: 2 d_sp = sqrt(H^2 + k^2) - H,
/// the first term 2 pi R gamma cos theta (1 - H / sqrt(H^2 + k^2)), alpha^2 = 2 d_sp / R. It keeps
/// the filling angle's (surface-tension) term that Willett's fit folds in: at contact it is
/// Willett's F(0) times 1 + sin(alpha0) sin(theta + alpha0) / cos theta, alpha0^2 = k / R. R = 2 r*
/// as for Willett; `strength` scales gamma.
[[nodiscard]] inline double capillary_force_rabinovich(double strength, double surface_tension, double contact_angle,
                                                       double reduced_radius, double volume,
                                                       double separation) noexcept {
  const double R = 2.0 * reduced_radius;
  const double H = std::max(separation, 0.0);
  const double k2 = 2.0 * volume / (std::numbers::pi * R);
  const double root = std::sqrt(H * H + k2);
  const double two_d = k2 / (root + H);  // = root - H, without its cancellation where H >> k
  const double alpha = std::sqrt(two_d / R);
  return strength * 2.0 * std::numbers::pi * R * surface_tension *
         (std::cos(contact_angle) * (1.0 - H / root) + std::sin(alpha) * std::sin(contact_angle + alpha));
}

/// `capillary`: the work of the Willett force from separation 0 to X,
///   W = F(0) 2 sqrt(V / R) int_0^{s(X)} ds / (1 + 2.1 s + 10 s^2), s = (X / 2) sqrt(R / V),
///     = F(0) 2 sqrt(V / R) (2 / d) [atan((20 s + 2.1) / d) - atan(2.1 / d)],  d = sqrt(40 - 2.1^2).
[[nodiscard]] inline double capillary_work(double strength, double surface_tension, double contact_angle,
                                           double reduced_radius, double volume, double separation) noexcept {
  const double R = 2.0 * reduced_radius;
  const double f0 = strength * 2.0 * std::numbers::pi * R * surface_tension * std::cos(contact_angle);
  const double s = 0.5 * std::max(separation, 0.0) * std::sqrt(R / volume), d = std::sqrt(40.0 - 2.1 * 2.1);
  return f0 * 2.0 * std::sqrt(volume / R) * (2.0 / d) * (std::atan((20.0 * s + 2.1) / d) - std::atan(2.1 / d));
}

/// `bridge-stretch`: the viscous force of the bridge stretched past the film, Pitois, Moucheront
/// & Chateau (2000, J. Colloid Interface Sci. 231, 26), as quoted in a secondary source:
///   F = c_b 6 pi mu r*^2 v / S (1 - 1 / sqrt(1 + 2 V / (pi R S^2)))^2,  R = 2 r*;
/// v < 0 separating, so F < 0 (it holds back). The radius convention follows from Reynolds'
/// film truncated at the bridge's wetted radius a: F = 6 pi mu r*^2 v / S (1 - S / H)^2 with
/// H = S + a^2 / (2 r*), and the liquid in the gap, V = pi a^2 S + pi a^4 / (4 r*), gives
/// H = sqrt(S^2 + V / (pi r*)), i.e. S / H = 1 / sqrt(1 + 2 V / (pi (2 r*) S^2)): Pitois' factor
/// with R = 2 r* (the sphere radius for equal spheres); V -> infinity is Reynolds'.
[[nodiscard]] inline double bridge_viscous_force(double strength, double viscosity, double reduced_radius,
                                                 double volume, double separation, double speed) noexcept {
  const double R = 2.0 * reduced_radius;
  const double S = std::max(separation, 1e-12);
  const double f = 1.0 - 1.0 / std::sqrt(1.0 + 2.0 * volume / (std::numbers::pi * R * S * S));
  return strength * 6.0 * std::numbers::pi * viscosity * reduced_radius * reduced_radius * speed / S * f * f;
}

}  // namespace pendular::kernels
