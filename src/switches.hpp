#pragma once
/// The model's switches (contact law, damping, lubrication law, minimum-separation criterion,
/// capillary form, DEM scheme and read-out, solver), one descriptor row per value: its name in
/// case files and on the command line, and the capability flags that solvers and callers ask
/// instead of naming a value. Parsing, `to_string`, the "allowed:" lists of error messages and
/// the JSON of a case are all generated from these rows (docs/case-file.md lists them).
///
/// The hot paths (right-hand side, DEM step) keep their inline `switch` over the enum; the rows
/// are read once per case (CollisionModel's constructor, validation, dispatch).
#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <utility>

#include <fmt/format.h>

namespace pendular {

enum class ContactLaw { hertz, kuwabara_kono, instantaneous };
enum class Damping { liggghts, limited };
enum class Lubrication { davis, reynolds, washino, truncated, none };
enum class MinSeparation { constant, glass_transition, max };
/// The closed form of the capillary bridge's force (`model.effects.capillary_form`): Willett et
/// al. (2000), what the discrepancy workflow fits, or Rabinovich et al. (2005), which keeps the
/// filling angle's term and serves synthetic data as a fuller truth than the fit's form.
enum class CapillaryForm { willett, rabinovich };
enum class DemScheme { plain, event_aware };
enum class DemReadout { paper, film_exit };
enum class SolverKind { reference, closed_form, dem };

/// Capabilities of a lubrication law.
struct LubricationTraits {
  /// The law has a force at all (false for `none`: a dry pair).
  bool has_force = true;
  /// A film whose pressure field the film effects (barus, cavitation, shear-thinning) can
  /// change: false for `none` and for `washino`, whose force is a fitted drag.
  bool film_law = true;
  /// The force also acts below h_min and in contact, with h_min in place of the gap (LIGGGHTS'
  /// `washino`): the speed can vanish there, so those phases watch for arrest.
  bool acts_below_min_separation = false;
  /// dv/dh integrates in closed form (the film integral I(u) of docs/model.md).
  bool film_integral = true;
};

/// Capabilities of a contact law.
struct ContactTraits {
  /// A force law integrated through the contact (in the smooth coordinates of ContactFrame);
  /// false for the instantaneous rebound, which has no contact phase.
  bool has_contact_phase = true;
};

/// Capabilities of a minimum-separation criterion.
struct MinSeparationTraits {
  bool uses_roughness = true;  ///< h_min reads model.roughness (constant, max)
};

struct NoTraits {};

/// One named value of a switch and its capabilities.
template <class Enum, class Traits>
struct Choice {
  std::string_view name;
  Enum value;
  Traits traits{};
};

/// All values of one switch, in the order of the "allowed:" lists.
template <class Enum, class Traits, std::size_t N>
struct ChoiceTable {
  std::string_view what;  ///< what the switch is, for messages ("lubrication law")
  std::array<Choice<Enum, Traits>, N> rows;

  [[nodiscard]] constexpr const Choice<Enum, Traits>& row(Enum value) const noexcept {
    for (const auto& r : rows) {
      if (r.value == value) return r;
    }
    return rows[0];  // unreachable for a value of Enum: every value has a row (tested)
  }
  [[nodiscard]] constexpr std::string_view name(Enum value) const noexcept { return row(value).name; }
  [[nodiscard]] constexpr const Traits& traits(Enum value) const noexcept { return row(value).traits; }
  [[nodiscard]] constexpr std::optional<Enum> find(std::string_view name) const noexcept {
    for (const auto& r : rows) {
      if (r.name == name) return r.value;
    }
    return std::nullopt;
  }
  /// "a, b, c" (or with each name in quotes).
  [[nodiscard]] std::string allowed(bool quoted = false) const {
    std::string out;
    for (const auto& r : rows) {
      out += quoted ? fmt::format("{}\"{}\"", out.empty() ? "" : ", ", r.name)
                    : fmt::format("{}{}", out.empty() ? "" : ", ", r.name);
    }
    return out;
  }
  /// "a, b" over the rows whose traits pass `keep` (e.g. the laws with a film integral).
  template <class Keep>
  [[nodiscard]] std::string allowed_if(Keep keep) const {
    std::string out;
    for (const auto& r : rows) {
      if (keep(r.traits)) out += fmt::format("{}{}", out.empty() ? "" : ", ", r.name);
    }
    return out;
  }
};

// clang-format off
inline constexpr ChoiceTable<ContactLaw, ContactTraits, 3> contact_laws{"contact law", {{
    {"hertz",         ContactLaw::hertz,         {.has_contact_phase = true}},
    {"kuwabara-kono", ContactLaw::kuwabara_kono, {.has_contact_phase = true}},
    {"instantaneous", ContactLaw::instantaneous, {.has_contact_phase = false}},
}}};

inline constexpr ChoiceTable<Damping, NoTraits, 2> damping_modes{"damping", {{
    {"liggghts", Damping::liggghts},
    {"limited",  Damping::limited},
}}};

inline constexpr ChoiceTable<Lubrication, LubricationTraits, 5> lubrication_laws{"lubrication law", {{
    {"davis",     Lubrication::davis,     {}},
    {"reynolds",  Lubrication::reynolds,  {}},
    {"washino",   Lubrication::washino,   {.film_law = false, .acts_below_min_separation = true,
                                           .film_integral = false}},
    {"truncated", Lubrication::truncated, {}},
    {"none",      Lubrication::none,      {.has_force = false, .film_law = false}},
}}};

inline constexpr ChoiceTable<MinSeparation, MinSeparationTraits, 3> min_separation_criteria{
    "minimum-separation criterion", {{
    {"constant",         MinSeparation::constant,         {.uses_roughness = true}},
    {"glass-transition", MinSeparation::glass_transition, {.uses_roughness = false}},
    {"max",              MinSeparation::max,              {.uses_roughness = true}},
}}};

inline constexpr ChoiceTable<CapillaryForm, NoTraits, 2> capillary_forms{"capillary form", {{
    {"willett",    CapillaryForm::willett},
    {"rabinovich", CapillaryForm::rabinovich},
}}};

inline constexpr ChoiceTable<DemScheme, NoTraits, 2> dem_schemes{"DEM scheme", {{
    {"plain",       DemScheme::plain},
    {"event-aware", DemScheme::event_aware},
}}};

inline constexpr ChoiceTable<DemReadout, NoTraits, 2> dem_readouts{"DEM read-out", {{
    {"paper",     DemReadout::paper},
    {"film-exit", DemReadout::film_exit},
}}};

inline constexpr ChoiceTable<SolverKind, NoTraits, 3> solver_kinds{"solver", {{
    {"reference",   SolverKind::reference},
    {"closed-form", SolverKind::closed_form},
    {"dem",         SolverKind::dem},
}}};
// clang-format on

[[nodiscard]] constexpr const LubricationTraits& traits(Lubrication v) noexcept { return lubrication_laws.traits(v); }
[[nodiscard]] constexpr const ContactTraits& traits(ContactLaw v) noexcept { return contact_laws.traits(v); }
[[nodiscard]] constexpr const MinSeparationTraits& traits(MinSeparation v) noexcept {
  return min_separation_criteria.traits(v);
}

[[nodiscard]] constexpr std::string_view to_string(ContactLaw v) noexcept { return contact_laws.name(v); }
[[nodiscard]] constexpr std::string_view to_string(Damping v) noexcept { return damping_modes.name(v); }
[[nodiscard]] constexpr std::string_view to_string(Lubrication v) noexcept { return lubrication_laws.name(v); }
[[nodiscard]] constexpr std::string_view to_string(MinSeparation v) noexcept { return min_separation_criteria.name(v); }
[[nodiscard]] constexpr std::string_view to_string(CapillaryForm v) noexcept { return capillary_forms.name(v); }
[[nodiscard]] constexpr std::string_view to_string(DemScheme v) noexcept { return dem_schemes.name(v); }
[[nodiscard]] constexpr std::string_view to_string(DemReadout v) noexcept { return dem_readouts.name(v); }
[[nodiscard]] constexpr std::string_view to_string(SolverKind v) noexcept { return solver_kinds.name(v); }

/// The value named `name` in `table`; throws InputError
/// "FIELD = "NAME" is not allowed; allowed: a, b, c" otherwise.
template <class Enum, class Traits, std::size_t N>
Enum parse_choice(const ChoiceTable<Enum, Traits, N>& table, std::string_view field, std::string_view name);

}  // namespace pendular

#include "pendular/errors.hpp"

namespace pendular {

template <class Enum, class Traits, std::size_t N>
Enum parse_choice(const ChoiceTable<Enum, Traits, N>& table, std::string_view field, std::string_view name) {
  if (const auto value = table.find(name)) return *value;
  throw InputError(fmt::format("{} = \"{}\" is not allowed; allowed: {}", field, name, table.allowed()));
}

}  // namespace pendular
