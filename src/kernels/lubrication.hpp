#pragma once
/// Lubrication force kernels (docs/model.md) and their closed-form integrals.
/// A positive force pushes the spheres apart; v is the approach speed -dh/dt.
#include <algorithm>
#include <cmath>
#include <numbers>

namespace pendular::kernels {

/// 6 pi mu r*^2 [N s], the coefficient shared by every lubrication law here.
[[nodiscard]] inline double lubrication_coefficient(double viscosity, double reduced_radius) noexcept {
  return 6.0 * std::numbers::pi * viscosity * reduced_radius * reduced_radius;
}

/// Davis finite-film factor f(h) = (1 - h/(2 h0 - h))^2 of seed Eq. 6 (Davis et al., ref. [12]
/// of the seed); f(h0) = 0, f(0) = 1.
[[nodiscard]] inline double davis_factor(double gap, double film_thickness) noexcept {
  const double q = 1.0 - gap / (2.0 * film_thickness - gap);
  return q * q;
}

/// Davis lubrication force, seed Eq. 6: F = 6 pi mu r*^2 v / h * (1 - h/(2 h0 - h))^2.
/// The film acts only for h_min < h < h0; the formula is evaluated as it stands for any
/// 0 < h < 2 h0, and callers switch it off outside the film (so that an integrator's trial
/// step just past h0 sees a smooth force).
/// Evaluated as 4 c v (h0 - h)^2 / (h (2 h0 - h)^2), the same expression with one division
/// (the fixed-step DEM evaluates it every step).
[[nodiscard]] inline double davis_force(double viscosity, double reduced_radius, double film_thickness, double gap,
                                        double approach_speed) noexcept {
  const double thinning = film_thickness - gap;     // h0 - h
  const double outer = 2.0 * film_thickness - gap;  // 2 h0 - h
  return 4.0 * lubrication_coefficient(viscosity, reduced_radius) * approach_speed * thinning * thinning /
         (gap * outer * outer);
}

/// Reynolds lubrication force between two spheres, F = 6 pi mu r*^2 v / h (Reynolds 1886;
/// the seed's Eq. 6 without the finite-film factor). Precondition 0 < h; as for davis_force,
/// callers switch it off outside the film.
[[nodiscard]] inline double reynolds_force(double viscosity, double reduced_radius, double gap,
                                           double approach_speed) noexcept {
  return lubrication_coefficient(viscosity, reduced_radius) * approach_speed / gap;
}

/// LIGGGHTS' own wet model, `cohesion washino/capillary/viscous` of LIGGGHTS-PUBLIC 3.8.0
/// (its cohesion model washino_capillary_viscous; after Nase et al. as cited by Shi &
/// McCarthy, Powder Technol. 184 (2008) 65, Eqs. 40-41), normal viscous part, zero surface
/// tension: F = 6 pi mu r*^2 v / max(h, h_min). LIGGGHTS writes it as 6 pi mu r* v /
/// max(ratio, h/r*) with `minSeparationDistanceRatio` = h_min / r* (a ratio to the reduced
/// radius), and applies it whenever the liquid bridge exists (here: h < h0), in overlap too,
/// with no finite-film factor.
[[nodiscard]] inline double washino_force(double viscosity, double reduced_radius, double gap, double min_separation,
                                          double approach_speed) noexcept {
  return lubrication_coefficient(viscosity, reduced_radius) * approach_speed / std::max(gap, min_separation);
}

/// Reynolds lubrication on a liquid domain truncated at radius R_d (pressure zero there), as an
/// SPH model of the squeezed film has it: for the paraboloidal gap h(r) = h + r^2/(2 r*),
/// integrating p(r) = 3 mu V r* (1/h(r)^2 - 1/h_c^2) over the disk gives
///   F = 6 pi mu r*^2 v / h (1 - h/h_c)^2,   h_c = h + R_d^2/(2 r*)  (the gap at the domain edge),
/// which tends to the Reynolds force as R_d -> infinity (rungs 6 and 7 of the SPH ladder).
[[nodiscard]] inline double truncated_force(double viscosity, double reduced_radius, double domain_radius, double gap,
                                            double approach_speed) noexcept {
  const double a = domain_radius * domain_radius / (2.0 * reduced_radius);  // h_c - h
  const double q = a / (gap + a);                                           // 1 - h/h_c
  return lubrication_coefficient(viscosity, reduced_radius) * approach_speed / gap * q * q;
}

/// I(u) for the truncated law, with A = R_d^2/(2 r* h0): the integral of (A/(w + A))^2 / w,
///   I(u) = ln((u + A)/(u (1 + A))) + A/(1 + A) - A/(u + A);  I -> -ln u as A -> infinity.
[[nodiscard]] inline double truncated_integral(double u, double A) noexcept {
  return std::log((u + A) / (u * (1.0 + A))) + A / (1.0 + A) - A / (u + A);
}

/// I(u) = integral_u^1 f(w h0)/w dw for the Davis factor (u = h/h0, 0 < u <= 1):
///   I(u) = 2 - ln u - 3 ln(2 - u) - 2/(2 - u)    (docs/model.md).
/// With it, v(h)/v0 = 1 - I(h/h0)/St through a viscous phase.
[[nodiscard]] inline double davis_integral(double u) noexcept {
  return 2.0 - std::log(u) - 3.0 * std::log(2.0 - u) - 2.0 / (2.0 - u);
}

/// I(u) = -ln u for the Reynolds law (docs/model.md).
[[nodiscard]] inline double reynolds_integral(double u) noexcept { return -std::log(u); }

}  // namespace pendular::kernels
