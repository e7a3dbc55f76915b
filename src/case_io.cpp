#include "src/case_io.hpp"

#include <cmath>
#include <fmt/format.h>
#include <toml++/toml.h>

#include "src/effects.hpp"
#include "pendular/errors.hpp"
#include "src/presets.hpp"
#include "src/toml_text.hpp"

namespace pendular {
namespace {

double number(const toml::node& node, const std::string& field) {
  if (auto v = node.value<double>()) return *v;  // accepts integers too
  throw InputError(fmt::format("{} = {} is not a number; allowed: a number in SI units", field, toml_text(node)));
}

std::string text(const toml::node& node, const std::string& field) {
  if (auto v = node.value<std::string>()) return *v;
  throw InputError(fmt::format("{} = {} is not a string; allowed: a quoted name", field, toml_text(node)));
}

template <class Enum, class Traits, std::size_t N>
Enum choice(const toml::node& node, const std::string& field, const ChoiceTable<Enum, Traits, N>& table) {
  return parse_choice(table, field, text(node, field));
}

void unknown_key(const std::string& field) { throw InputError(fmt::format("{} is not a known case key", field)); }

void apply_sphere_key(Sphere& s, double* restitution, const std::string& table, const std::string& key,
                      const toml::node& node) {
  const std::string field = table + "." + key;
  if (key == "radius")
    s.radius = number(node, field);
  else if (key == "density")
    s.density = number(node, field);
  else if (key == "youngs_modulus")
    s.youngs_modulus = number(node, field);
  else if (key == "poisson_ratio")
    s.poisson_ratio = number(node, field);
  else if (key == "restitution_dry" && restitution)
    *restitution = number(node, field);
  else
    unknown_key(field);
}

void apply_liquid_key(Liquid& l, const std::string& key, const toml::node& node) {
  const std::string field = "liquid." + key;
  if (key == "viscosity")
    l.viscosity = number(node, field);
  else if (key == "film_thickness")
    l.film_thickness = number(node, field);
  else if (key == "surface_tension")
    l.surface_tension = number(node, field);
  else if (key == "density")
    l.density = number(node, field);
  else
    unknown_key(field);
}

/// One key of [model.effects] (strength 0 = off), by its row in effect_specs. A value out of its
/// row's range is refused here, with the key spelled as given (snake_case, or an older
/// kebab-case alias); validate() checks the whole case again after reading.
void apply_effect_key(Effects& e, const std::string& key, const toml::node& node) {
  const std::string field = "model.effects." + key;
  if (key == capillary_form_key || key == capillary_form_alias) {
    const auto form = node.value<std::string>();
    const auto value = form ? capillary_forms.find(*form) : std::nullopt;
    if (!value) {
      throw InputError(
          fmt::format("{} = {} is not allowed; allowed: {}", field, toml_text(node), capillary_forms.allowed(true)));
    }
    e.capillary_form = *value;
    return;
  }
  const EffectSpec* spec = find_effect_key(key);
  if (!spec) throw InputError(fmt::format("{} is not a known effect; allowed: {}", field, allowed_effect_keys()));
  const double value = number(node, field);
  if (!spec->upper_is_film_thickness) check_effect_value(*spec, key, value, 0.0);
  e.*spec->value = value;
}

void apply_model_key(Model& m, const std::string& key, const toml::node& node) {
  const std::string field = "model." + key;
  if (key == "contact") {
    m.contact = choice(node, field, contact_laws);
  } else if (key == "damping") {
    m.damping = choice(node, field, damping_modes);
  } else if (key == "lubrication") {
    m.lubrication = choice(node, field, lubrication_laws);
  } else if (key == "min_separation") {
    m.min_separation = choice(node, field, min_separation_criteria);
  } else if (key == "glass_transition_pressure") {
    m.glass_transition_pressure = number(node, field);
  } else if (key == "roughness") {
    m.roughness = number(node, field);
  } else if (key == "kuwabara_kono_speed") {
    m.kuwabara_kono_speed = number(node, field);
  } else if (key == "time_limit") {
    m.time_limit = number(node, field);
  } else if (key == "domain_radius") {
    m.domain_radius = number(node, field);
  } else if (key == "effects") {
    const toml::table* t = node.as_table();
    if (!t) throw InputError("model.effects must be a table ([model.effects])");
    for (const auto& [k, value] : *t) apply_effect_key(m.effects, std::string(k.str()), value);
  } else if (key.rfind("effects.", 0) == 0) {  // --set model.effects.id=value
    apply_effect_key(m.effects, key.substr(8), node);
  } else {
    unknown_key(field);
  }
}

/// Applies one table of keys; target keys are collected for after [sphere] is known.
void apply_table(Case& c, toml::table& target_overrides, const std::string& table, const toml::table& keys) {
  for (const auto& [k, node] : keys) {
    const std::string key(k.str());
    if (table == "sphere")
      apply_sphere_key(c.striker, &c.restitution_dry, table, key, node);
    else if (table == "target") {
      Sphere probe;
      apply_sphere_key(probe, nullptr, table, key, node);  // checks name and type now
      target_overrides.insert_or_assign(key, node);
    } else if (table == "liquid")
      apply_liquid_key(c.liquid, key, node);
    else if (table == "model")
      apply_model_key(c.model, key, node);
    else if (table == "solver") {
      if (key == "rtol")
        c.solver.rtol = number(node, "solver.rtol");
      else if (key == "max_steps")
        c.solver.max_steps = static_cast<long>(number(node, "solver.max_steps"));
      else
        unknown_key("solver." + key);
    } else {
      throw InputError(
          fmt::format("[{}] is not a known case table; allowed: sphere, target, "
                      "liquid, model, solver (and sph for `pendular sph`)",
                      table));
    }
  }
}

void require_keys(const toml::table& file, const std::string& table, std::initializer_list<const char*> keys,
                  const std::string& path) {
  const toml::table* t = file[table].as_table();
  for (const char* key : keys) {
    if (!t || !t->contains(key)) {
      throw InputError(
          fmt::format("case file {}: {}.{} is missing (every key of [sphere] and "
                      "[liquid] must be given)",
                      path, table, key));
    }
  }
}

}  // namespace

Case load_case(const CaseSource& source) {
  if (source.file && source.preset) throw InputError("give either --case or --preset, not both");
  Case c = source.preset ? preset(*source.preset) : default_case();
  toml::table target_overrides;
  if (source.file) {
    const toml::table file = read_toml_file(*source.file, "case file");
    require_keys(file, "sphere", {"radius", "density", "youngs_modulus", "poisson_ratio", "restitution_dry"},
                 *source.file);
    require_keys(file, "liquid", {"viscosity", "film_thickness", "surface_tension", "density"}, *source.file);
    for (const auto& [name, node] : file) {
      const toml::table* t = node.as_table();
      if (!t) throw InputError(fmt::format("case file {}: {} must be a table", *source.file, name.str()));
      if (name.str() == "sph") continue;  // read by `pendular sph`
      apply_table(c, target_overrides, std::string(name.str()), *t);
    }
    c.name = *source.file;
  }
  for (const std::string& s : source.sets) {
    const Assignment a = parse_assignment(s);
    apply_table(c, target_overrides, a.table, a.value);
  }
  c.target = c.striker;
  for (const auto& [k, node] : target_overrides) {
    apply_sphere_key(c.target, nullptr, "target", std::string(k.str()), node);
  }
  validate(c);
  return c;
}

nlohmann::json to_json(const Case& c) {
  auto sphere = [](const Sphere& s) {
    return nlohmann::json{{"radius", s.radius},
                          {"density", s.density},
                          {"youngs_modulus", s.youngs_modulus},
                          {"poisson_ratio", s.poisson_ratio}};
  };
  nlohmann::json j;
  j["name"] = c.name;
  j["sphere"] = sphere(c.striker);
  j["sphere"]["restitution_dry"] = c.restitution_dry;
  j["target"] = sphere(c.target);
  j["liquid"] = {{"viscosity", c.liquid.viscosity},
                 {"film_thickness", c.liquid.film_thickness},
                 {"surface_tension", c.liquid.surface_tension},
                 {"density", c.liquid.density}};
  j["model"] = {{"contact", to_string(c.model.contact)},
                {"damping", to_string(c.model.damping)},
                {"lubrication", to_string(c.model.lubrication)},
                {"min_separation", to_string(c.model.min_separation)},
                {"glass_transition_pressure", c.model.glass_transition_pressure},
                {"roughness", c.model.roughness}};
  j["model"]["time_limit"] = c.model.time_limit ? nlohmann::json(*c.model.time_limit) : nullptr;
  j["model"]["domain_radius"] = c.model.domain_radius ? nlohmann::json(*c.model.domain_radius) : nullptr;
  j["model"]["kuwabara_kono_speed"] = c.model.kuwabara_kono_speed;
  const Effects& e = c.model.effects;
  nlohmann::json effects;
  for (const EffectSpec& spec : effect_specs) effects[std::string(spec.key)] = e.*spec.value;
  effects[std::string(capillary_form_key)] = to_string(e.capillary_form);
  j["model"]["effects"] = effects;
  j["solver"] = {{"rtol", c.solver.rtol},
                 {"max_steps", c.solver.max_steps},
                 {"dem",
                  {{"dt", c.solver.dem.dt},
                   {"stride", c.solver.dem.stride},
                   {"readout", to_string(c.solver.dem.readout)},
                   {"scheme", to_string(c.solver.dem.scheme)},
                   {"t_end", c.solver.dem.t_end}}}};
  return j;
}

}  // namespace pendular
