#include "src/capabilities.hpp"

#include <fmt/format.h>

#include "pendular/errors.hpp"
#include "src/effects.hpp"

namespace pendular {

std::optional<std::string> unsupported(const Case& c, SolverKind solver) {
  const std::string_view name = to_string(solver);
  switch (solver) {
    case SolverKind::reference: return std::nullopt;
    case SolverKind::closed_form: {
      if (const EffectSpec* effect = first_reference_only_effect(c.model.effects)) {
        return fmt::format(
            "--solver {}: model.effects.{} changes the force in or beyond the film, which only the reference "
            "solver integrates (the closed form carries the effects {}); use --solver reference",
            name, effect->key, closed_form_effect_keys());
      }
      if (c.model.time_limit) {
        return fmt::format(
            "--solver {}: model.time_limit is not supported (the closed form has no time); "
            "use --solver reference",
            name);
      }
      if (!traits(c.model.lubrication).film_integral) {
        const std::string allowed =
            lubrication_laws.allowed_if([](const LubricationTraits& t) { return t.film_integral; });
        return fmt::format(
            "--solver {}: model.lubrication = \"{}\" has no closed form (its viscous force acts in "
            "contact); allowed: {}",
            name, to_string(c.model.lubrication), allowed);
      }
      return std::nullopt;
    }
    case SolverKind::dem:
      if (c.model.effects.any()) break;
      return std::nullopt;
  }
  return fmt::format(
      "--solver {}: [model.effects] are model terms of the reference solver only; use --solver reference", name);
}

void require_supported(const Case& c, SolverKind solver) {
  if (auto reason = unsupported(c, solver)) throw InputError(*reason);
}

}  // namespace pendular
