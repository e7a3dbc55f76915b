#include "src/effects.hpp"

#include <cmath>

#include <fmt/format.h>

#include "pendular/errors.hpp"

namespace pendular {

const EffectSpec* find_effect_key(std::string_view key) noexcept {
  for (const EffectSpec& s : effect_specs) {
    if (s.key == key || (!s.alias.empty() && s.alias == key)) return &s;
  }
  return nullptr;
}

const EffectSpec* find_effect_id(std::string_view id) noexcept {
  for (const EffectSpec& s : effect_specs) {
    if (s.is_effect() && s.id == id) return &s;
  }
  return nullptr;
}

const EffectSpec* first_reference_only_effect(const Effects& e) noexcept {
  for (const EffectSpec& s : effect_specs) {
    if (s.is_effect() && !s.in_closed_form() && e.*s.value > 0.0) return &s;
  }
  return nullptr;
}

std::string closed_form_effect_keys() {
  std::string keys;
  for (const EffectSpec& s : effect_specs) {
    if (s.is_effect() && s.in_closed_form()) keys += fmt::format("{}{}", keys.empty() ? "" : ", ", s.key);
  }
  return keys;
}

bool in_range(const EffectSpec& spec, double value, double film_thickness) noexcept {
  const double upper = spec.upper_is_film_thickness ? film_thickness : spec.upper;
  if (!std::isfinite(value)) return false;
  const bool above = spec.lower_open ? value > spec.lower : value >= spec.lower;
  const bool below = spec.upper_open ? value < upper : value <= upper;
  return above && below;
}

std::string range_text(const EffectSpec& spec, std::string_view key, double film_thickness) {
  const double upper = spec.upper_is_film_thickness ? film_thickness : spec.upper;
  std::string unit(spec.unit);
  if (!spec.bound_note.empty()) unit += fmt::format(" ({})", spec.bound_note);
  if (spec.is_effect()) return fmt::format("0 (off) <= {} <= {} {}", key, upper, unit);
  return fmt::format("{} {} {} {} {}{}", spec.lower, spec.lower_open ? "<" : "<=", key,
                     spec.upper_open ? "<" : "<=", upper, unit.empty() ? "" : " " + unit);
}

void check_effect_value(const EffectSpec& spec, std::string_view key, double value, double film_thickness) {
  if (in_range(spec, value, film_thickness)) return;
  throw InputError(fmt::format("model.effects.{} = {} is out of range; allowed: {}", key, value,
                               range_text(spec, key, film_thickness)));
}

std::string allowed_effect_keys() {
  std::string effects, parameters;
  for (const EffectSpec& s : effect_specs) {
    std::string& list = s.is_effect() ? effects : parameters;
    list += fmt::format("{}{}", list.empty() ? "" : ", ", s.key);
  }
  return fmt::format("{} (and their parameters {}, {}; the kebab-case spellings of older case files are accepted too)",
                     effects, parameters, capillary_form_key);
}

}  // namespace pendular
