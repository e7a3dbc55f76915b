#pragma once
/// Solid-contact force kernels (docs/model.md, seed Eq. 5). Pure functions of the parameters and
/// the overlap; no solver types. Sign convention: a positive force pushes the spheres apart.
#include <algorithm>
#include <cmath>
#include <numbers>

namespace pendular::kernels {

/// Parameters of the LIGGGHTS Hertz normal contact between two spheres.
struct HertzParams {
  double effective_modulus;  ///< Y* [Pa], 1/Y* = (1 - nu_i^2)/E_i + (1 - nu_j^2)/E_j
  double reduced_radius;     ///< R* [m]
  double reduced_mass;       ///< m* [kg]
  double beta;               ///< damping ratio beta [-], <= 0 (0: elastic)
};

/// LIGGGHTS' damping ratio for a restitution e (LIGGGHTS-PUBLIC `normal_model_hertz`, as used
/// by the seed, Eq. 5): beta = ln e / sqrt(ln^2 e + pi^2). e = 1 gives beta = 0.
[[nodiscard]] inline double liggghts_beta(double e) noexcept {
  const double l = std::log(e);
  return l / std::sqrt(l * l + std::numbers::pi * std::numbers::pi);
}

/// Repulsive normal force of the LIGGGHTS Hertz model (seed Eq. 5, LIGGGHTS documentation of
/// `model hertz`): F = k_n delta + gamma_n d(delta)/dt with
///   k_n = 4/3 Y* sqrt(R* delta),  S_n = 2 Y* sqrt(R* delta),
///   gamma_n = -2 sqrt(5/6) beta sqrt(S_n m*)  (>= 0 since beta <= 0).
/// `overlap_rate` is d(delta)/dt (> 0 while compressing), so the damping opposes it.
/// Unclipped: near the end of the restitution phase the force turns slightly attractive.
/// Precondition: overlap >= 0.
[[nodiscard]] inline double hertz_force(const HertzParams& p, double overlap, double overlap_rate) noexcept {
  const double root = std::sqrt(p.reduced_radius * overlap);
  const double k_n = 4.0 / 3.0 * p.effective_modulus * root;
  const double s_n = 2.0 * p.effective_modulus * root;
  const double gamma_n = -2.0 * std::sqrt(5.0 / 6.0) * p.beta * std::sqrt(s_n * p.reduced_mass);
  return k_n * overlap + gamma_n * overlap_rate;
}

/// The Hertz force clipped at zero (no tension; LIGGGHTS `limitForce on`).
[[nodiscard]] inline double hertz_force_limited(const HertzParams& p, double overlap, double overlap_rate) noexcept {
  return std::max(0.0, hertz_force(p, overlap, overlap_rate));
}

/// Parameters of the Kuwabara-Kono viscoelastic Hertz contact.
struct KuwabaraKonoParams {
  double effective_modulus;  ///< Y* [Pa]
  double reduced_radius;     ///< R* [m]
  double dissipation;        ///< A [s], the material's dissipative constant
};

/// Repulsive normal force of the Kuwabara & Kono (1987, Jpn. J. Appl. Phys. 26, 1230) contact in
/// the form of Brilliantov, Spahn, Hertzsch & Poeschel (1996, Phys. Rev. E 53, 5382, Eq. 29):
///   F = K (delta^{3/2} + (3/2) A delta^{1/2} d(delta)/dt),  K = 4/3 Y* sqrt(R*),
/// the elastic Hertz force and the dissipation of a viscoelastic sphere, whose restitution falls
/// with the impact speed as 1 - e ~ (A v^{1/5}) (Schwager & Poeschel 1998). Unclipped: the
/// damping term turns it attractive near the end of the restitution phase.
[[nodiscard]] inline double kuwabara_kono_force(const KuwabaraKonoParams& p, double overlap,
                                                double overlap_rate) noexcept {
  const double K = 4.0 / 3.0 * p.effective_modulus * std::sqrt(p.reduced_radius);
  return K * std::sqrt(overlap) * (overlap + 1.5 * p.dissipation * overlap_rate);
}

/// Instantaneous hard-sphere contact: the approach speed v turns into -e_dry v at h = 0
/// (Davis, Serayssol & Hinch 1986). Returns the new approach speed.
[[nodiscard]] inline double instantaneous_rebound(double e_dry, double approach_speed) noexcept {
  return -e_dry * approach_speed;
}

}  // namespace pendular::kernels
