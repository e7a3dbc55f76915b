#pragma once
/// The collision of a case as a complete LIGGGHTS 3.x input: Hertz contact with LIGGGHTS' own
/// damping and the case's e_dry, and for a wet case LIGGGHTS' `cohesion washino/capillary/viscous`
/// with zero surface tension, its bridge reaching exactly h0 and its minimum separation the case's
/// constant h_min. The spheres start where pendular's DEM starts them, and the input stops as its
/// `paper` read-out does: at the first output instant after the film acted with the gap back at
/// h0 (rebound), or at the end time (agglomerated, e from the final velocities). Its last line of
/// output: `pendular-result e=<value> outcome=<rebound|agglomerated>`.
#include <optional>
#include <string>

#include "src/case.hpp"

namespace pendular::validation {

/// Why LIGGGHTS cannot run this case (a law it does not have, an effect it lacks), naming the key
/// and what it would need; nothing when it can.
std::optional<std::string> liggghts_unsupported(const Case& c);

/// The input for impact speed v0 at the case's DEM time step, output stride and end time.
/// InputError with liggghts_unsupported's reason.
std::string liggghts_input(const Case& c, double v0);

}  // namespace pendular::validation
