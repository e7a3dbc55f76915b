#pragma once
/// The closed-form solution (docs/model.md): through a viscous phase v(h)/v0 = 1 - I(h/h0)/St,
/// so with switch-off at h_in, rebound at e_dry v(h_in) and switch-on at h_out,
///   e = e_dry (1 - I(h_in/h0)/St) - I(h_out/h0)/St,
/// e = 0 where this is <= 0 or v reaches zero first. For the glass-transition and max criteria
/// h_in and h_out are roots of h = h_gt(v(h)) (GSL Brent). This generalises Ennis, Tardos &
/// Pfeffer (1991), St_c = (1 + 1/e_dry) ln(h0/h_a), to the Davis factor.
/// The contact enters through its restitution at the speed of solid contact: e_dry for
/// instantaneous and Hertz in both damping modes (`limited` is calibrated to realise e_dry), the
/// Kuwabara-Kono law's own e(v). Of [model.effects] it carries those that keep the film's force:
/// the gap effects (roughness, ehd: h_min = max(criterion, effect gap), switch-off and switch-on
/// as roots of h = h_min(v(h))), liquid-inertia (the approach starts at V = 1 - loss, so
/// V(u) = 1 - loss - I(u)/St) and edry-velocity (e_dry(v) at the contact speed).
#include "src/case.hpp"
#include "src/outcome.hpp"

namespace pendular {

/// Outcome with e, the outcome, final velocities, the events (gap and approach speed; times are
/// NaN), the closest gap, the signed outcome and the energy account. Solver stats are zero.
Outcome solve_closed_form(const Case& c, double v0);

/// The film integral I(u) of a lubrication law (0 for `none`); `truncation` is
/// A = R_d^2/(2 r* h0), used by the truncated law only. Throws InputError for washino, which
/// has none (its force acts in contact).
double film_integral(Lubrication law, double u, double truncation);

}  // namespace pendular
