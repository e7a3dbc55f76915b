#include "src/case.hpp"

#include <cmath>
#include <numbers>

#include <fmt/format.h>

#include "pendular/errors.hpp"
#include "src/kernels/effects.hpp"

namespace pendular {
namespace {

using std::numbers::pi;

/// Throws InputError "FIELD = VALUE is out of range; allowed: RANGE" unless `ok`.
void require(bool ok, std::string_view field, double value, std::string_view range) {
  if (!ok || std::isnan(value)) {
    throw InputError(fmt::format("{} = {} is out of range; allowed: {}", field, value, range));
  }
}

bool positive_finite(double x) { return std::isfinite(x) && x > 0.0; }

bool within(double x, double lo, double hi) { return std::isfinite(x) && x >= lo && x <= hi; }

/// The ranges are those of real spheres (docs/case-file.md): a micrometre powder to a metre
/// boulder; aerogel-light to osmium-heavy; a soft gel to diamond.
void validate_sphere(const Sphere& s, std::string_view table) {
  auto name = [&](std::string_view key) { return fmt::format("{}.{}", table, key); };
  require(within(s.radius, 1e-6, 1.0), name("radius"), s.radius, "1e-6 <= radius <= 1 m");
  require(within(s.density, 10.0, 25e3), name("density"), s.density, "10 <= density <= 25000 kg/m^3");
  require(within(s.youngs_modulus, 1e4, 1.2e12), name("youngs_modulus"), s.youngs_modulus,
          "1e4 <= youngs_modulus <= 1.2e12 Pa (a soft gel to diamond)");
  require(std::isfinite(s.poisson_ratio) && s.poisson_ratio > -1.0 && s.poisson_ratio < 0.5, name("poisson_ratio"),
          s.poisson_ratio, "-1 < poisson_ratio < 0.5");
}

}  // namespace

void validate_materials(const Case& c) {
  validate_sphere(c.striker, "sphere");
  validate_sphere(c.target, "target");
  require(std::isfinite(c.restitution_dry) && c.restitution_dry > 0.0 && c.restitution_dry <= 1.0,
          "sphere.restitution_dry", c.restitution_dry, "0 < restitution_dry <= 1");
  const Liquid& l = c.liquid;
  require(within(l.viscosity, 1e-5, 1e5), "liquid.viscosity", l.viscosity,
          "1e-5 <= viscosity <= 1e5 Pa s (a light solvent to a silicone gum)");
  const double r_star = reduced_radius(c);
  require(positive_finite(l.film_thickness) && l.film_thickness >= 1e-9 && l.film_thickness < r_star,
          "liquid.film_thickness", l.film_thickness,
          fmt::format("1e-9 m <= film_thickness < reduced radius ({} m)", r_star));
  require(within(l.surface_tension, 1e-4, 3.0), "liquid.surface_tension", l.surface_tension,
          "1e-4 <= surface_tension <= 3 N/m");
  require(within(l.density, 50.0, 25e3), "liquid.density", l.density, "50 <= density <= 25000 kg/m^3");
}

void validate_model(const Case& c) {
  const Model& m = c.model;
  const double h0 = c.liquid.film_thickness;
  require(within(m.glass_transition_pressure, 1e3, 1e11), "model.glass_transition_pressure",
          m.glass_transition_pressure, "1e3 <= glass_transition_pressure <= 1e11 Pa");
  if (traits(m.min_separation).uses_roughness) {
    require(
        positive_finite(m.roughness) && m.roughness < h0, "model.roughness", m.roughness,
        fmt::format("0 < roughness < film_thickness ({} m) for min_separation = {}", h0, to_string(m.min_separation)));
  } else {
    require(std::isfinite(m.roughness) && m.roughness >= 0.0, "model.roughness", m.roughness, "roughness >= 0 m");
  }
  if (m.lubrication == Lubrication::truncated) {
    const double r_star = reduced_radius(c);
    if (!m.domain_radius) throw InputError("model.domain_radius is missing; required for lubrication = \"truncated\"");
    require(positive_finite(*m.domain_radius) && *m.domain_radius < r_star, "model.domain_radius", *m.domain_radius,
            fmt::format("0 < domain_radius < reduced radius ({} m)", r_star));
  }
  if (m.time_limit) {
    require(positive_finite(*m.time_limit), "model.time_limit", *m.time_limit, "time_limit > 0 s");
  }
  require(positive_finite(m.kuwabara_kono_speed) && m.kuwabara_kono_speed <= 100.0, "model.kuwabara_kono_speed",
          m.kuwabara_kono_speed, "0 < kuwabara_kono_speed <= 100 m/s");
  if (m.contact == ContactLaw::kuwabara_kono && m.effects.edry_velocity > 0.0) {
    throw InputError(fmt::format(
        "model.effects.edry_velocity = {} with contact = \"kuwabara-kono\": that law has its own speed-dependent "
        "restitution; allowed with kuwabara-kono: edry_velocity = 0",
        m.effects.edry_velocity));
  }
}

void validate_effects(const Case& c) {
  const Model& m = c.model;
  const Effects& e = m.effects;
  const double h0 = c.liquid.film_thickness;
  for (const EffectSpec& spec : effect_specs) check_effect_value(spec, spec.key, e.*spec.value, h0);
  if (!traits(m.lubrication).film_law) {
    for (const EffectSpec& spec : effect_specs) {
      if (!spec.needs_film_law() || !(e.*spec.value > 0.0)) continue;
      const std::string allowed = lubrication_laws.allowed_if([](const LubricationTraits& t) { return t.film_law; });
      throw InputError(
          fmt::format("model.effects.{} = {} needs a film law; lubrication = {} has none it can "
                      "change (allowed: {})",
                      spec.key, e.*spec.value, to_string(m.lubrication), allowed));
    }
  }
  if (e.bridge()) {
    const double rupture =
        kernels::rupture_distance(e.contact_angle, kernels::bridge_volume(e.bridge_volume, reduced_radius(c), h0));
    require(rupture > h0, "model.effects.bridge_volume", e.bridge_volume,
            fmt::format("a bridge that outlasts the film: (1 + theta/2) (c_V pi r* h0^2)^(1/3) = {} m must exceed "
                        "film_thickness = {} m",
                        rupture, h0));
  }
}

void validate_solver(const Case& c) {
  require(std::isfinite(c.solver.rtol) && c.solver.rtol >= 1e-14 && c.solver.rtol <= 1e-3, "solver.rtol", c.solver.rtol,
          "1e-14 <= rtol <= 1e-3");
  require(c.solver.max_steps >= 1000 && c.solver.max_steps <= 1000000000, "solver.max_steps",
          static_cast<double>(c.solver.max_steps), "1000 <= max_steps <= 1e9");
  const DemSettings& d = c.solver.dem;
  require(std::isfinite(d.dt) && d.dt >= 1e-12 && d.dt <= 1e-3, "--dt", d.dt, "1e-12 <= dt <= 1e-3 s");
  require(d.stride >= 1, "--stride", static_cast<double>(d.stride), "stride >= 1");
  require(positive_finite(d.t_end), "model.time_limit", d.t_end, "time_limit > 0 s");
}

void validate(const Case& c) {
  validate_materials(c);
  validate_model(c);
  validate_effects(c);
  validate_solver(c);
}

double mass(const Sphere& s) { return s.density * 4.0 / 3.0 * pi * s.radius * s.radius * s.radius; }

double reduced_radius(const Case& c) {
  return c.striker.radius * c.target.radius / (c.striker.radius + c.target.radius);
}

double reduced_mass(const Case& c) {
  const double mi = mass(c.striker);
  const double mj = mass(c.target);
  return mi * mj / (mi + mj);
}

double effective_modulus(const Case& c) {
  auto compliance = [](const Sphere& s) { return (1.0 - s.poisson_ratio * s.poisson_ratio) / s.youngs_modulus; };
  return 1.0 / (compliance(c.striker) + compliance(c.target));
}

double stokes_number(const Case& c, double v0) {
  const double r = reduced_radius(c);
  return reduced_mass(c) * v0 / (6.0 * pi * c.liquid.viscosity * r * r);
}

double impact_speed(const Case& c, double St) {
  const double r = reduced_radius(c);
  return St * 6.0 * pi * c.liquid.viscosity * r * r / reduced_mass(c);
}

double capillary_number(const Case& c, double v0) {
  return 3.0 * c.liquid.viscosity * v0 * reduced_radius(c) / (c.liquid.surface_tension * c.liquid.film_thickness);
}

double hertz_max_overlap(const Case& c, double v0) {
  return std::pow(15.0 * reduced_mass(c) * v0 * v0 / (16.0 * effective_modulus(c) * std::sqrt(reduced_radius(c))), 0.4);
}

double hertz_contact_time(const Case& c, double v0) {
  const double m = reduced_mass(c), Y = effective_modulus(c);
  return 2.868 * std::pow(m * m / (reduced_radius(c) * Y * Y * v0), 0.2);
}

void validate_impact_speed(const Case& c, double v0, const std::string& what) {
  constexpr double lowest = 1e-6, highest = 100.0;
  if (!within(v0, lowest, highest)) {
    throw InputError(
        fmt::format("{} is out of range; allowed: impact speeds {} <= v0 <= {} m/s", what, lowest, highest));
  }
  if (c.model.contact == ContactLaw::instantaneous) return;
  const double r_star = reduced_radius(c), overlap = hertz_max_overlap(c, v0);
  if (overlap > max_overlap_fraction * r_star) {
    // the speed at which the overlap reaches the limit: delta ~ v0^(4/5)
    const double v_limit = v0 * std::pow(max_overlap_fraction * r_star / overlap, 1.25);
    throw InputError(fmt::format(
        "{}: the Hertz overlap would reach {:.3g} m, {:.3g} of the reduced radius r* = {:.3g} m, beyond the small "
        "overlap Hertz contact assumes; allowed: at most {} r*, i.e. v0 <= {:.4g} m/s for these spheres",
        what, overlap, overlap / r_star, r_star, max_overlap_fraction, v_limit));
  }
}

}  // namespace pendular
