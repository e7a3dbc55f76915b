// Parameters, presets and case input: Table I values, derived quantities, validation messages.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>

#include <gtest/gtest.h>

#include "src/case_io.hpp"
#include "pendular/errors.hpp"
#include "src/presets.hpp"

using namespace pendular;

namespace {

std::string input_error_of(const CaseSource& source) {
  try {
    load_case(source);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

std::string write_temp(const std::string& name, const std::string& text) {
  const auto path = std::filesystem::temp_directory_path() / name;
  std::ofstream(path) << text;
  return path.string();
}

const char* complete_case = R"(
[sphere]
radius = 0.005
density = 2500.0
youngs_modulus = 63e9
poisson_ratio = 0.2
restitution_dry = 0.97
[liquid]
viscosity = 0.5
film_thickness = 100e-6
surface_tension = 0.02
density = 960.0
[model]
min_separation = "constant"
roughness = 2e-6
)";

}  // namespace

TEST(Presets, AllTenFromTableOneAndSectionThree) {
  struct Expected {
    const char* name;
    double rho, E, nu, e_dry, mu, h0, ra;
  };
  // Table I (rho, E, nu, e_dry, mu), section III.C (h0), III.B (roughness) of the seed.
  const Expected expected[] = {
      {"stainless-steel-smooth", 7960, 200e9, 0.265, 0.90, 3, 168e-6, 1e-6},
      {"stainless-steel-sandblasted", 7960, 200e9, 0.265, 0.82, 3, 181e-6, 10e-6},
      {"stainless-steel-14um", 7960, 200e9, 0.265, 0.72, 3, 200e-6, 14e-6},
      {"stainless-steel-32.5um", 7960, 200e9, 0.265, 0.65, 3, 220e-6, 32.5e-6},
      {"chrome-steel-smooth", 7800, 200e9, 0.27, 0.95, 3, 168e-6, 1e-6},
      {"chrome-steel-14um", 7800, 200e9, 0.27, 0.66, 3, 200e-6, 14e-6},
      {"chrome-steel-32.5um", 7800, 200e9, 0.27, 0.53, 3, 220e-6, 32.5e-6},
      {"alumina-smooth", 3900, 380e9, 0.22, 0.99, 1, 100e-6, 1e-6},
      {"alumina-44um", 3900, 380e9, 0.22, 0.22, 1, 100e-6, 44e-6},
      {"alumina-57um", 3900, 380e9, 0.22, 0.22, 1, 100e-6, 57e-6},
  };
  ASSERT_EQ(presets().size(), std::size(expected));
  for (const Expected& x : expected) {
    SCOPED_TRACE(x.name);
    const Case& c = preset(x.name);
    EXPECT_EQ(c.striker.radius, 12.7e-3);
    EXPECT_EQ(c.striker.density, x.rho);
    EXPECT_EQ(c.striker.youngs_modulus, x.E);
    EXPECT_EQ(c.striker.poisson_ratio, x.nu);
    EXPECT_EQ(c.restitution_dry, x.e_dry);
    EXPECT_EQ(c.liquid.viscosity, x.mu);
    EXPECT_EQ(c.liquid.film_thickness, x.h0);
    EXPECT_EQ(c.model.roughness, x.ra);
    EXPECT_NO_THROW(validate(c));
  }
}

TEST(DerivedQuantities, StokesNumberOfTheSeedsSmoothSteelCase) {
  const Case& c = preset("stainless-steel-smooth");
  const double r = 12.7e-3;
  const double m = 7960.0 * 4.0 / 3.0 * std::numbers::pi * r * r * r;
  const double St = (m / 2) * 0.205 / (6 * std::numbers::pi * 3.0 * (r / 2) * (r / 2));
  EXPECT_NEAR(stokes_number(c, 0.205), St, 1e-14 * St);  // same formula, rounding only
  EXPECT_NEAR(stokes_number(c, 0.205), 3.07, 0.005);     // the seed's "St = 3" (III.D)
  EXPECT_NEAR(impact_speed(c, stokes_number(c, 0.205)), 0.205, 1e-15);
}

TEST(DerivedQuantities, EffectiveModulusOfEqualSpheres) {
  const Case& c = preset("alumina-smooth");
  EXPECT_NEAR(effective_modulus(c), 380e9 / (2 * (1 - 0.22 * 0.22)), 1e-3);
}

TEST(CaseInput, PresetWithOverrides) {
  const Case c =
      load_case({std::nullopt, "chrome-steel-14um", {"model.min_separation=constant", "sphere.radius=0.01"}});
  EXPECT_EQ(c.model.min_separation, MinSeparation::constant);
  EXPECT_EQ(c.striker.radius, 0.01);
  EXPECT_EQ(c.target.radius, 0.01);  // [sphere] is both spheres unless [target] overrides
}

TEST(CaseInput, FileWithTargetOverride) {
  const std::string text = std::string(complete_case) + "[target]\nradius = 0.01\n";
  const Case c = load_case({write_temp("pendular_case_target.toml", text), std::nullopt, {}});
  EXPECT_EQ(c.striker.radius, 0.005);
  EXPECT_EQ(c.target.radius, 0.01);
  EXPECT_EQ(c.target.density, 2500.0);
  EXPECT_EQ(c.model.roughness, 2e-6);
}

TEST(CaseInput, BadInputNamesFieldValueAndRange) {
  std::string msg = input_error_of({std::nullopt, std::nullopt, {"sphere.restitution_dry=1.5"}});
  EXPECT_NE(msg.find("sphere.restitution_dry"), std::string::npos) << msg;
  EXPECT_NE(msg.find("1.5"), std::string::npos) << msg;
  EXPECT_NE(msg.find("0 < restitution_dry <= 1"), std::string::npos) << msg;

  msg = input_error_of({std::nullopt, std::nullopt, {"liquid.film_thickness=-1e-6"}});
  EXPECT_NE(msg.find("liquid.film_thickness = -1e-06"), std::string::npos) << msg;

  msg = input_error_of({std::nullopt, std::nullopt, {"liquid.viscosity=nan"}});
  EXPECT_NE(msg.find("liquid.viscosity = nan"), std::string::npos) << msg;

  msg = input_error_of({std::nullopt, std::nullopt, {"sphere.restitution_dry=0"}});
  EXPECT_NE(msg.find("restitution_dry"), std::string::npos) << msg;

  msg = input_error_of({std::nullopt, std::nullopt, {"model.colour=3"}});
  EXPECT_NE(msg.find("model.colour"), std::string::npos) << msg;

  msg = input_error_of({std::nullopt, std::nullopt, {"model.lubrication=stokes"}});
  EXPECT_NE(msg.find("davis, reynolds, washino, truncated, none"), std::string::npos) << msg;

  msg = input_error_of({std::nullopt, "glass-beads", {}});
  EXPECT_NE(msg.find("glass-beads"), std::string::npos) << msg;
  EXPECT_NE(msg.find("alumina-57um"), std::string::npos) << msg;

  msg = input_error_of({std::nullopt, std::nullopt, {"radius=3"}});
  EXPECT_NE(msg.find("malformed"), std::string::npos) << msg;

  msg = input_error_of({std::nullopt, std::nullopt, {"sphere.radius=big"}});
  EXPECT_NE(msg.find("sphere.radius"), std::string::npos) << msg;

  msg = input_error_of({std::nullopt, std::nullopt, {"solver.max_steps=10"}});
  EXPECT_NE(msg.find("1000 <= max_steps <= 1e9"), std::string::npos) << msg;

  msg = input_error_of({std::nullopt, std::nullopt, {"model.effects.capillary-form=\"lambert\""}});
  EXPECT_NE(msg.find("\"willett\", \"rabinovich\""), std::string::npos) << msg;
}

TEST(CaseInput, TruncatedLawNeedsItsDomainRadius) {
  EXPECT_NE(input_error_of({std::nullopt, std::nullopt, {"model.lubrication=truncated"}}).find("model.domain_radius"),
            std::string::npos);
  const Case c = load_case({std::nullopt, std::nullopt, {"model.lubrication=truncated", "model.domain_radius=2e-3"}});
  EXPECT_EQ(c.model.domain_radius.value(), 2e-3);
  EXPECT_NE(input_error_of({std::nullopt, std::nullopt, {"model.lubrication=truncated", "model.domain_radius=1"}})
                .find("0 < domain_radius"),
            std::string::npos);
}

TEST(CaseInput, FileMustGiveEverySphereAndLiquidKey) {
  const std::string text = "[sphere]\nradius = 0.005\n[liquid]\nviscosity = 1.0\n";
  const std::string msg = input_error_of({write_temp("pendular_case_partial.toml", text), std::nullopt, {}});
  EXPECT_NE(msg.find("sphere.density is missing"), std::string::npos) << msg;
}

TEST(CaseInput, RoughnessMustBeInsideTheFilmForTheConstantCriterion) {
  const std::string msg =
      input_error_of({std::nullopt, "alumina-57um", {"model.min_separation=constant", "liquid.film_thickness=50e-6"}});
  EXPECT_NE(msg.find("model.roughness"), std::string::npos) << msg;
}

TEST(CaseInput, ShippedExampleIsTheDefaultCase) {
  const Case c = load_case({std::string(PENDULAR_SOURCE_DIR) + "/cases/example.toml", std::nullopt, {}});
  const Case& d = default_case();
  EXPECT_EQ(c.striker.density, d.striker.density);
  EXPECT_EQ(c.restitution_dry, d.restitution_dry);
  EXPECT_EQ(c.liquid.film_thickness, d.liquid.film_thickness);
  EXPECT_EQ(c.model.glass_transition_pressure, d.model.glass_transition_pressure);
}
