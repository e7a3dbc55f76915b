#pragma once
/// Built-in material x roughness presets from the seed paper: Table I (spheres, e_dry, viscosity)
/// and section III.C (film thicknesses after draining: 168/181/200/220 um for metal, 100 um for
/// alumina) and III.B (roughness = median radius of the applied microspheres or powder;
/// sandblasted Ra ~ 10 um; "smooth" is Ra < 1 um, taken as 1 um).
#include <span>
#include <string_view>

#include "src/case.hpp"

namespace pendular {

struct Preset {
  std::string_view name;
  std::string_view material;  ///< stainless-steel | chrome-steel | alumina
  Case value;
};

/// All presets, in the order of Table I.
std::span<const Preset> presets();

/// The preset with this name; throws InputError listing the known names otherwise.
const Case& preset(std::string_view name);

/// The built-in default case: stainless-steel-smooth with the glass-transition criterion
/// at P_gt = 9 MPa (the seed's best fit for smooth steel).
const Case& default_case();

}  // namespace pendular
