#include "src/presets.hpp"

#include <array>
#include <string>

#include "pendular/errors.hpp"

namespace pendular {
namespace {

struct Material {
  std::string_view name;
  Sphere sphere;
  double viscosity;  ///< silicone oil used with this material [Pa s]
};

// Table I of the seed paper.
constexpr Material stainless{"stainless-steel", {12.7e-3, 7960.0, 200e9, 0.265}, 3.0};
constexpr Material chrome{"chrome-steel", {12.7e-3, 7800.0, 200e9, 0.27}, 3.0};
constexpr Material alumina{"alumina", {12.7e-3, 3900.0, 380e9, 0.22}, 1.0};

Preset make(std::string_view name, const Material& mat, double e_dry, double h0, double ra) {
  Case c;
  c.name = std::string(name);
  c.striker = mat.sphere;
  c.target = mat.sphere;
  c.restitution_dry = e_dry;
  c.liquid.viscosity = mat.viscosity;
  c.liquid.film_thickness = h0;
  c.model.roughness = ra;
  return Preset{name, mat.name, c};
}

const std::array<Preset, 10>& table() {
  static const std::array<Preset, 10> all = {
      make("stainless-steel-smooth", stainless, 0.90, 168e-6, 1e-6),
      make("stainless-steel-sandblasted", stainless, 0.82, 181e-6, 10e-6),
      make("stainless-steel-14um", stainless, 0.72, 200e-6, 14e-6),
      make("stainless-steel-32.5um", stainless, 0.65, 220e-6, 32.5e-6),
      make("chrome-steel-smooth", chrome, 0.95, 168e-6, 1e-6),
      make("chrome-steel-14um", chrome, 0.66, 200e-6, 14e-6),
      make("chrome-steel-32.5um", chrome, 0.53, 220e-6, 32.5e-6),
      make("alumina-smooth", alumina, 0.99, 100e-6, 1e-6),
      make("alumina-44um", alumina, 0.22, 100e-6, 44e-6),
      make("alumina-57um", alumina, 0.22, 100e-6, 57e-6),
  };
  return all;
}

}  // namespace

std::span<const Preset> presets() { return table(); }

const Case& preset(std::string_view name) {
  std::string known;
  for (const Preset& p : table()) {
    if (p.name == name) return p.value;
    known += known.empty() ? "" : ", ";
    known += p.name;
  }
  throw InputError("preset = \"" + std::string(name) + "\" is unknown; allowed: " + known);
}

const Case& default_case() { return preset("stainless-steel-smooth"); }

}  // namespace pendular
