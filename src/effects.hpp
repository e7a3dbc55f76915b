#pragma once
/// The candidate effects of `[model.effects]`: each a real model term of the reference solver,
/// off at strength 0, where the model is exactly the baseline. One descriptor row per effect (and
/// per parameter of one) below the struct that holds their values: its id, case key, unit,
/// allowed range, kind, the hooks through which the collision model applies a gap or film
/// effect, and its entry in the discrepancy workflow's catalogue. Validation, case reading, the
/// case's JSON, the "allowed:" lists and the catalogue all loop over the rows.
///
/// Adding an effect that sets the minimum separation (kind `gap`) or changes the film's force
/// (kind `film`): its kernel in src/kernels/effects.hpp, its value in `Effects` and its row in
/// `effect_specs`. A bridge, entry or contact effect also needs its place in the phase logic of
/// src/collision_model.cpp, as capillary, bridge-stretch, liquid-inertia and edry-velocity have.
#include <algorithm>
#include <array>
#include <cstddef>
#include <string>
#include <string_view>
#include <utility>

#include "src/kernels/effects.hpp"
#include "src/kernels/lubrication.hpp"
#include "src/switches.hpp"

namespace pendular {

/// Values of `[model.effects]` (kernels and sources in src/kernels/effects.hpp).
struct Effects {
  double roughness = 0.0;       ///< Ra_eff [m]: h_min = max(Ra_eff, the criterion's h_min)
  double capillary = 0.0;       ///< lambda [-]: bridge capillary force, lambda x (gamma cos theta)
  double barus = 0.0;           ///< alpha [1/Pa]: mu = mu0 exp(alpha p) in the film; it locks at h_B
  double ehd = 0.0;             ///< c_e [-]: h_min = max(h_min, c_e h_e), h_e the EHD gap
  double edry_velocity = 0.0;   ///< c_g [(s/m)^{1/5}]: e_dry(v) = e_dry (1 - c_g (v^{1/5} - v_ref^{1/5}))
  double cavitation = 0.0;      ///< 1 / p_c [1/Pa]: film tension limited to p_c on separation
  double bridge_stretch = 0.0;  ///< c_b [-]: viscous force of the bridge stretched past h0
  double liquid_inertia = 0.0;  ///< c_m [-]: speed lost on film entry, c_m rho_l pi r* h0^2 / m*
  double shear_thinning =
      0.0;  ///< tau [s]: mu = mu0 / (1 + tau gamma_dot) in the film (not in the workflow's catalogue)
  double edry_reference_speed = 0.1;  ///< v_ref [m/s], where e_dry(v) = e_dry
  double contact_angle = 0.0;         ///< theta [rad] of the bridge (capillary, rupture distance)
  double bridge_volume = 1.0;         ///< c_V [-]: bridge volume V = c_V pi r* h0^2
  CapillaryForm capillary_form = CapillaryForm::willett;

  [[nodiscard]] bool bridge() const noexcept;  ///< a bridge effect is on (capillary, bridge-stretch)
  [[nodiscard]] bool any() const noexcept;     ///< any effect is on
};

/// What an effect acts on; the collision model applies each kind at its own place.
enum class EffectKind {
  gap,          ///< raises h_min (the gap where the film stops acting)
  film,         ///< changes the film's force (and may also set a gap: barus)
  bridge,       ///< the liquid bridge's capillary force (during and after the film)
  bridge_drag,  ///< the viscous drag of the bridge stretched past h0, linear in the speed
  entry,        ///< an impulse on film entry
  contact,      ///< the dry contact itself
  parameter,    ///< not an effect: a parameter of the effects above
};

/// The case quantities an effect's hook needs.
struct EffectContext {
  double viscosity;          ///< mu0 [Pa s]
  double reduced_radius;     ///< r* [m]
  double effective_modulus;  ///< Y* [Pa]
};

/// The gap below which the film is off, for an effect of this strength at approach speed v [m].
using GapHook = double (*)(const EffectContext&, double strength, double speed) noexcept;
/// The film's force with this effect, given the force without it [N].
using FilmHook = double (*)(const EffectContext&, double strength, double gap, double speed, double force) noexcept;

/// How the discrepancy workflow fits an effect: the symbol and unit of the strength it fits, the
/// range where a fitted strength means the named physics (outside it, the term absorbs something
/// else), the range the screening scans, and one line on what it does to e(St).
struct CandidateSpec {
  bool listed = false;  ///< in the workflow's catalogue
  std::string_view strength, unit;
  double plausible_lo = 0.0, plausible_hi = 0.0;
  double scan_lo = 0.0, scan_hi = 0.0;
  std::string_view signature;
  /// The fitted strength is a factor c_R on each row's own roughness (h_min = max(c_R Ra, ...)),
  /// kept below 0.95 h0.
  bool scales_roughness = false;
};

/// One row: an effect, or a parameter of one.
struct EffectSpec {
  std::string_view id;     ///< its name as a value (`--effects`, reports): kebab-case
  std::string_view key;    ///< its key in `[model.effects]`: snake_case
  std::string_view alias;  ///< the key's older kebab-case spelling, still accepted ("" if none)
  double Effects::*value;
  EffectKind kind;
  std::string_view unit;  ///< for messages
  double lower;           ///< allowed: lower <(=) value <(=) upper
  bool lower_open;
  double upper;
  bool upper_open;
  bool upper_is_film_thickness = false;  ///< the upper bound is the case's h0 (roughness)
  std::string_view bound_note;           ///< what the upper bound means, for messages
  GapHook gap = nullptr;
  FilmHook film = nullptr;
  CandidateSpec candidate{};

  [[nodiscard]] constexpr bool is_effect() const noexcept { return kind != EffectKind::parameter; }
  /// A film effect changes a film's pressure field: it needs a film law (davis, reynolds, truncated).
  [[nodiscard]] constexpr bool needs_film_law() const noexcept { return film != nullptr; }
  /// The closed form carries it: a gap set by the speed alone (the film's force unchanged), an
  /// impulse on film entry, a dry restitution that depends on the impact speed, or a drag past
  /// h0 linear in the speed (a quadrature in the gap, like the film's). Film effects and the
  /// capillary bridge make the force nonlinear in v and need the reference solver.
  [[nodiscard]] constexpr bool in_closed_form() const noexcept {
    return (kind == EffectKind::gap && film == nullptr) || kind == EffectKind::entry || kind == EffectKind::contact ||
           kind == EffectKind::bridge_drag;
  }
};

namespace effect_hooks {

inline double own_gap(const EffectContext&, double strength, double) noexcept { return strength; }

inline double ehd_gap(const EffectContext& c, double strength, double speed) noexcept {
  return strength * kernels::ehd_gap(c.viscosity, c.reduced_radius, speed, c.effective_modulus);
}

inline double barus_gap(const EffectContext& c, double strength, double speed) noexcept {
  return kernels::barus_gap(c.viscosity, c.reduced_radius, speed, strength);
}

/// The Barus film in place of the isoviscous Reynolds force, keeping the law's finite-film or
/// truncation factor F_law / F_Reynolds (an approximation, see docs/model.md).
inline double barus_film(const EffectContext& c, double strength, double gap, double speed, double force) noexcept {
  const double reynolds = kernels::reynolds_force(c.viscosity, c.reduced_radius, gap, speed);
  return reynolds != 0.0
             ? kernels::barus_force(c.viscosity, c.reduced_radius, strength, gap, speed) * (force / reynolds)
             : 0.0;
}

/// Tension limited to p_c = 1 / strength: only the separating film (v < 0) is changed.
inline double cavitation_film(const EffectContext& c, double strength, double gap, double speed,
                              double force) noexcept {
  if (speed >= 0.0) return force;
  return force * kernels::cavitation_factor(c.viscosity, c.reduced_radius, speed, 1.0 / strength, gap);
}

inline double shear_thinning_film(const EffectContext& c, double strength, double gap, double speed,
                                  double force) noexcept {
  return force * kernels::shear_thinning_factor(strength, c.reduced_radius, speed, gap);
}

}  // namespace effect_hooks

// Plausible ranges (the catalogue): factors on a measured quantity (c_R, lambda, c_e) within
// 0.3-3 of it, and so c_b on the Pitois drag (a lubrication result for the bridge that Pitois et
// al.'s measurements follow; with c_b up to 10 the drag at c_V = 1 mimicked a shear-thinning
// film, an effect outside the catalogue); the O(1) coefficient of a phenomenological term (c_m
// on the cap's film mass) within a decade; alpha of oils 3-100 GPa^-1; p_c from 10 kPa
// (degassed, below ambient) to 10 MPa (a liquid under tension, Joseph 1998). Scan ranges: the
// screening's grid. The catalogue's order is the order of the rows.
// clang-format off
inline constexpr std::array effect_specs{
    EffectSpec{"roughness", "roughness", "", &Effects::roughness, EffectKind::gap,
               "m", 0.0, false, 0.0, false, true, "the film thickness",
               effect_hooks::own_gap, nullptr,
               {true, "c_R", "-", 0.3, 3.0, 0.1, 3.0,
                "h_min = max(c_R Ra, h_gt): contact on asperities, St_c independent of mu v at fixed Ra", true}},
    EffectSpec{"capillary", "capillary", "", &Effects::capillary, EffectKind::bridge,
               "", 0.0, false, 100.0, false, false, "",
               nullptr, nullptr,
               {true, "lambda", "-", 0.3, 3.0, 0.1, 10.0,
                "bridge attraction x lambda gamma cos(theta): e^2 lowered by ~1/v0^2, steep onset at St_c"}},
    EffectSpec{"barus", "barus", "", &Effects::barus, EffectKind::film,
               "1/Pa", 0.0, false, 1e-5, false, false, "",
               effect_hooks::barus_gap, effect_hooks::barus_film,
               {true, "alpha", "1/Pa", 3e-9, 1e-7, 1e-9, 1e-6,
                "mu = mu0 exp(alpha p): the film locks at h_B ~ (alpha mu v)^(1/2), like the glass transition"}},
    EffectSpec{"ehd", "ehd", "", &Effects::ehd, EffectKind::gap,
               "", 0.0, false, 1e3, false, false, "",
               effect_hooks::ehd_gap, nullptr,
               {true, "c_e", "-", 0.3, 3.0, 0.1, 30.0,
                "h_min = max(h_min, c_e h_e), h_e ~ (mu v / Y*)^(2/5): a mu v and modulus dependent gap"}},
    EffectSpec{"edry-velocity", "edry_velocity", "edry-velocity", &Effects::edry_velocity, EffectKind::contact,
               "(s/m)^(1/5)", 0.0, false, 10.0, false, false, "",
               nullptr, nullptr,
               {true, "c_g", "(s/m)^(1/5)", 0.02, 1.0, 0.01, 1.0,
                "e_dry falls as v^(1/5): e lowered at high St, the plateau slopes"}},
    EffectSpec{"cavitation", "cavitation", "", &Effects::cavitation, EffectKind::film,
               "1/Pa", 0.0, false, 1e-2, false, false, "p_c >= 100 Pa",
               nullptr, effect_hooks::cavitation_film,
               {true, "1/p_c", "1/Pa", 1e-7, 1e-4, 1e-8, 1e-3,
                "film tension limited to p_c on separation: e raised, more at high mu v"}},
    EffectSpec{"bridge-stretch", "bridge_stretch", "bridge-stretch", &Effects::bridge_stretch, EffectKind::bridge_drag,
               "", 0.0, false, 100.0, false, false, "",
               nullptr, nullptr,
               {true, "c_b", "-", 0.3, 3.0, 0.1, 30.0,
                "viscous drag of the bridge stretched past h0: e lowered by ~1/St on separation"}},
    EffectSpec{"liquid-inertia", "liquid_inertia", "liquid-inertia", &Effects::liquid_inertia, EffectKind::entry,
               "", 0.0, false, 100.0, false, false, "",
               nullptr, nullptr,
               {true, "c_m", "-", 0.1, 10.0, 0.1, 30.0,
                "speed lost to the film's mass on entry: a plateau below e_dry growing with h0^2/(r m*)"}},
    // outside the catalogue on purpose: the hidden effect the workflow's tests must not name
    EffectSpec{"shear-thinning", "shear_thinning", "shear-thinning", &Effects::shear_thinning, EffectKind::film,
               "s", 0.0, false, 1.0, false, false, "",
               nullptr, effect_hooks::shear_thinning_film, {}},
    EffectSpec{"edry-reference-speed", "edry_reference_speed", "edry-reference-speed", &Effects::edry_reference_speed,
               EffectKind::parameter, "m/s", 0.0, true, 100.0, false, false, ""},
    EffectSpec{"contact-angle", "contact_angle", "contact-angle", &Effects::contact_angle, EffectKind::parameter,
               "rad", 0.0, false, 1.5, true, false, ""},
    EffectSpec{"bridge-volume", "bridge_volume", "bridge-volume", &Effects::bridge_volume, EffectKind::parameter,
               "", 0.0, true, 100.0, false, false, ""},
};
// clang-format on

/// Calls f.template operator()<I>() for every row index I, unrolled at compile time, so that a
/// hook read from a row inside f is a constant and its call is direct (and inlined): the
/// collision model composes its effects this way without an indirect call.
template <class F>
constexpr void for_each_effect_spec(F&& f) {
  [&]<std::size_t... I>(std::index_sequence<I...>) { (f.template operator()<I>(), ...); }
  (std::make_index_sequence<effect_specs.size()>{});
}

// Unrolled over the rows (bridge_force asks bridge() in the right-hand side).
inline bool Effects::bridge() const noexcept {
  bool on = false;
  for_each_effect_spec([&]<std::size_t I>() {
    constexpr const EffectSpec& spec = effect_specs[I];
    if constexpr (spec.kind == EffectKind::bridge || spec.kind == EffectKind::bridge_drag) {
      on = on || this->*spec.value > 0.0;
    }
  });
  return on;
}

inline bool Effects::any() const noexcept {
  bool on = false;
  for_each_effect_spec([&]<std::size_t I>() {
    constexpr const EffectSpec& spec = effect_specs[I];
    if constexpr (spec.is_effect()) on = on || this->*spec.value > 0.0;
  });
  return on;
}

/// h_min raised by the effects that set a gap (kind gap, barus): max(h, each one's gap at speed
/// v). Unrolled over the rows, as the collision model's right-hand side calls it.
[[nodiscard]] inline double effect_gap(const Effects& e, const EffectContext& context, double speed,
                                       double h) noexcept {
  for_each_effect_spec([&]<std::size_t I>() {
    constexpr const EffectSpec& spec = effect_specs[I];
    if constexpr (spec.gap != nullptr) {
      const double strength = e.*spec.value;
      if (strength > 0.0) h = std::max(h, spec.gap(context, strength, speed));
    }
  });
  return h;
}

/// The key of `capillary_form` (an enum, not a number) and its alias.
inline constexpr std::string_view capillary_form_key = "capillary_form";
inline constexpr std::string_view capillary_form_alias = "capillary-form";

/// The row of the first effect on in `e` that the closed form does not carry (see
/// EffectSpec::in_closed_form), or nullptr if there is none.
[[nodiscard]] const EffectSpec* first_reference_only_effect(const Effects& e) noexcept;
/// The keys of the effects the closed form carries, "roughness, ehd, ...".
[[nodiscard]] std::string closed_form_effect_keys();

/// The row whose key or alias is `key`, or nullptr.
[[nodiscard]] const EffectSpec* find_effect_key(std::string_view key) noexcept;
/// The row of the effect with this id, or nullptr.
[[nodiscard]] const EffectSpec* find_effect_id(std::string_view id) noexcept;

/// Whether `value` is in the row's allowed range (h0: the case's film thickness).
[[nodiscard]] bool in_range(const EffectSpec& spec, double value, double film_thickness) noexcept;
/// The allowed range as messages write it, with the key spelled `key`:
/// "0 (off) <= barus <= 1e-05 1/Pa" for an effect, "0 <= contact_angle < 1.5 rad" for a parameter.
[[nodiscard]] std::string range_text(const EffectSpec& spec, std::string_view key, double film_thickness);
/// Throws InputError "model.effects.KEY = VALUE is out of range; allowed: RANGE" unless in range.
void check_effect_value(const EffectSpec& spec, std::string_view key, double value, double film_thickness);
/// "roughness, capillary, ... (and their parameters ...)", for the unknown-key message.
[[nodiscard]] std::string allowed_effect_keys();

}  // namespace pendular
