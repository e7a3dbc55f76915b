#pragma once
/// The fixed-step DEM integrator: LIGGGHTS' half-step velocity Verlet (`fix nve/sphere`) for the
/// two spheres, with the forces of the same kernels as the reference (seed section III.D:
/// dt = 1e-8 s, output every 1000 steps, stop at 0.2 s).
///
/// Schemes:
///  - `plain`: as LIGGGHTS does it. Each step: v += dt/2 a; x += dt v; a = F(x, v_half)/m;
///    v += dt/2 a. The force is a function of the current state only (the h_min cut-off, the
///    contact and the film edge switch inside steps wherever they fall) and is evaluated with
///    the half-step velocity, so the scheme is first order for these velocity-dependent forces.
///  - `event-aware`: the same kicks and drift, but (i) the closing kick uses the force at the
///    new velocity (two fixed-point corrections), which makes it second order for a smooth
///    force, and (ii) a step in which a force switch happens (film entry and exit, h_min
///    switch-off and switch-on, contact start and end) is split at the switch, located by
///    bisection on the step's cubic Hermite interpolant, and the phase logic of CollisionModel
///    takes over from there; (iii) a Hertz contact runs in the smooth coordinates of
///    ContactFrame with fixed Heun steps of dsigma = dt/T, because the delta^{1/4} damping is
///    not smooth in t at either end of contact and caps any fixed t-step scheme at order 1.25.
///
/// Read-outs:
///  - `paper` (the seed's, section III.D): at output instants (every `stride` steps), the
///    spheres count as separated at the first instant where the total force is zero after the
///    force-active phase; we read "after the force-active phase" as "with the gap back at h0 or
///    more", because the force is also exactly zero inside the h_min cut-off window right after
///    contact, and reading there would report the dry rebound. If that never happens before
///    t_end, agglomerated, with e from the final velocities (their separation speed over v0).
///  - `film-exit` (the reference's): the relative speed where the gap returns to h0 (plain: at
///    the end of the step that crosses h0); arrest and t_end give e = 0.
#include <functional>

#include "src/case.hpp"
#include "src/outcome.hpp"

namespace pendular {

/// Solves one collision with the case's DEM settings (case.solver.dem). stats.steps counts
/// the time steps taken (split steps count once). Precondition: validate(c) passed, v0 > 0.
Outcome solve_dem(const Case& c, double v0);

/// Called after every step of the event-aware scheme with the time and the state (sphere
/// displacements from their starting positions and velocities): a trajectory for tools.
using StepObserver = std::function<void(double t, const State& y)>;

/// The event-aware scheme with an observer of every step (case.solver.dem.scheme is ignored).
Outcome solve_dem_observed(const Case& c, double v0, const StepObserver& observe);

/// Where the DEM places the spheres: h0 + 100.5 v0 dt, so that film contact falls in the
/// middle of step 101 (peers such as LIGGGHTS must start from the same gap to compare).
double dem_start_gap(const Case& c, double v0);

}  // namespace pendular
