#pragma once
/// The SPH free sphere (rung 7) against the reference solver: the same two spheres, film and
/// truncated lubrication law (lubrication = "truncated", model.domain_radius).
#include <span>
#include <vector>

#include "sph/sph_references.hpp"
#include "src/case.hpp"

namespace pendular::sph {

/// The reference case of a free-sphere SPH case: steel spheres of its radius, the film of its
/// gap and viscosity, truncated at its domain radius, no solid contact within the run.
pendular::Case reference_case(const FreeSphereCase& c);
/// The reference solver's gap and approach speed at each of `times` [s] after film contact,
/// from one solve that ends at the last of them (its dense output in between).
std::vector<FreeSphereState> reference_states(const pendular::Case& ref, const FreeSphereCase& c,
                                              std::span<const double> times);
/// The reference solver's gap and approach speed at time t after film contact (a solve to t).
FreeSphereState reference_state(const pendular::Case& ref, const FreeSphereCase& c, double t);

}  // namespace pendular::sph
