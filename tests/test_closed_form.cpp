// The reference's accuracy claim: the CVODE reference agrees with the closed form to
// |de| <= 1e-9 for St 0.3-100, Davis and Reynolds, every h_min criterion, instantaneous and
// Hertz contact (both damping modes), on steel and alumina presets.
#include <cctype>
#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "reference/closed_form.hpp"
#include "reference/reference_solver.hpp"
#include "pendular/errors.hpp"
#include "src/presets.hpp"

using namespace pendular;

struct Combination {
  const char* preset;
  Lubrication law;
  MinSeparation criterion;
  ContactLaw contact;
  Damping damping;
};

/// Reference against closed form at 24 Stokes numbers, 0.3 to 100 (both sides of St_c): the
/// outcome, e to the reference's claimed 1e-9, and the closest gap and the signed outcome (what
/// St_c brackets) as well. Returns the largest |de|; calls `each(v0, closed-form e)` per point.
template <class Each = void (*)(double, double)>
double sweep_against_reference(
    const Case& c, Each each = [](double, double) {}) {
  const int n = 24;
  double worst = 0.0;
  for (int i = 0; i < n; ++i) {
    const double St = 0.3 * std::pow(100.0 / 0.3, i / double(n - 1));
    const double v0 = impact_speed(c, St);
    const Outcome ref = solve_reference(c, v0);
    const Outcome exact = solve_closed_form(c, v0);
    EXPECT_EQ(ref.rebound, exact.rebound) << "St " << St;
    EXPECT_NEAR(ref.e, exact.e, 1e-9) << "St " << St;  // the reference's claimed accuracy
    EXPECT_NEAR(ref.closest_gap, exact.closest_gap, 1e-9 * c.liquid.film_thickness) << "St " << St;
    EXPECT_NEAR(ref.signed_outcome, exact.signed_outcome, 1e-9) << "St " << St;
    worst = std::max(worst, std::abs(ref.e - exact.e));
    each(v0, exact.e);
  }
  return worst;
}

class ReferenceAgainstClosedForm : public ::testing::TestWithParam<Combination> {};

TEST_P(ReferenceAgainstClosedForm, SweepOverStokesNumber) {
  const Combination& k = GetParam();
  Case c = preset(k.preset);
  c.model.lubrication = k.law;
  c.model.min_separation = k.criterion;
  c.model.contact = k.contact;
  c.model.damping = k.damping;
  c.model.domain_radius = 2e-3;  // used by the truncated law only
  RecordProperty("worst_abs_de", std::to_string(sweep_against_reference(c)));
}

const Combination combinations[] = {
    // every law x criterion on smooth steel with Hertz/liggghts
    {"stainless-steel-smooth", Lubrication::davis, MinSeparation::glass_transition, ContactLaw::hertz,
     Damping::liggghts},
    {"stainless-steel-smooth", Lubrication::davis, MinSeparation::constant, ContactLaw::hertz, Damping::liggghts},
    {"stainless-steel-smooth", Lubrication::davis, MinSeparation::max, ContactLaw::hertz, Damping::liggghts},
    {"stainless-steel-smooth", Lubrication::reynolds, MinSeparation::glass_transition, ContactLaw::hertz,
     Damping::liggghts},
    {"stainless-steel-smooth", Lubrication::reynolds, MinSeparation::constant, ContactLaw::hertz, Damping::liggghts},
    {"stainless-steel-smooth", Lubrication::reynolds, MinSeparation::max, ContactLaw::hertz, Damping::liggghts},
    // instantaneous contact and limited damping
    {"stainless-steel-32.5um", Lubrication::davis, MinSeparation::max, ContactLaw::instantaneous, Damping::liggghts},
    {"stainless-steel-32.5um", Lubrication::reynolds, MinSeparation::constant, ContactLaw::instantaneous,
     Damping::liggghts},
    {"chrome-steel-14um", Lubrication::davis, MinSeparation::glass_transition, ContactLaw::hertz, Damping::limited},
    // alumina
    {"alumina-smooth", Lubrication::davis, MinSeparation::glass_transition, ContactLaw::hertz, Damping::liggghts},
    {"alumina-44um", Lubrication::davis, MinSeparation::constant, ContactLaw::hertz, Damping::limited},
    {"alumina-57um", Lubrication::reynolds, MinSeparation::max, ContactLaw::instantaneous, Damping::liggghts},
    // the SPH cross-check's law, truncated at a 2 mm domain (model.domain_radius below)
    {"stainless-steel-smooth", Lubrication::truncated, MinSeparation::glass_transition, ContactLaw::hertz,
     Damping::liggghts},
    {"alumina-44um", Lubrication::truncated, MinSeparation::constant, ContactLaw::hertz, Damping::limited},
    // the Kuwabara-Kono contact (its restitution depends on the contact speed)
    {"stainless-steel-smooth", Lubrication::davis, MinSeparation::glass_transition, ContactLaw::kuwabara_kono,
     Damping::liggghts},
    {"alumina-44um", Lubrication::reynolds, MinSeparation::constant, ContactLaw::kuwabara_kono, Damping::limited},
};

std::string combination_name(const ::testing::TestParamInfo<Combination>& info) {
  const Combination& k = info.param;
  std::string name = std::string(k.preset) + "_" + std::string(to_string(k.law)) + "_" +
                     std::string(to_string(k.criterion)) + "_" + std::string(to_string(k.contact)) + "_" +
                     std::string(to_string(k.damping));
  for (char& ch : name) {
    if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
  }
  return name;
}

INSTANTIATE_TEST_SUITE_P(Presets, ReferenceAgainstClosedForm, ::testing::ValuesIn(combinations), combination_name);

/// A case with the effects the closed form carries (gap, entry, contact), alone and together.
struct EffectCombination {
  const char* name;
  const char* preset;
  MinSeparation criterion;
  ContactLaw contact;
  Damping damping;
  double roughness_factor;  ///< model.effects.roughness = factor x the preset's Ra (0: off)
  double ehd;
  double edry_velocity;
  double liquid_inertia;
  double bridge_stretch;
  bool thick_film;  ///< 2 mm spheres in a 500 um film: liquid-inertia's loss a few per cent
};

class ReferenceAgainstClosedFormWithEffects : public ::testing::TestWithParam<EffectCombination> {};

TEST_P(ReferenceAgainstClosedFormWithEffects, SweepOverStokesNumber) {
  const EffectCombination& k = GetParam();
  Case c = preset(k.preset);
  c.model.min_separation = k.criterion;
  c.model.contact = k.contact;
  c.model.damping = k.damping;
  if (k.thick_film) {
    c.striker.radius = c.target.radius = 2e-3;
    c.liquid.film_thickness = 500e-6;
  }
  Effects& fx = c.model.effects;
  fx.roughness = k.roughness_factor * c.model.roughness;
  fx.ehd = k.ehd;
  fx.edry_velocity = k.edry_velocity;
  fx.liquid_inertia = k.liquid_inertia;
  fx.bridge_stretch = k.bridge_stretch;
  Case without = c;
  without.model.effects = Effects{};
  double effect_size = 0.0;
  const double worst = sweep_against_reference(c, [&](double v0, double e) {
    effect_size = std::max(effect_size, std::abs(e - solve_closed_form(without, v0).e));
  });
  EXPECT_GT(effect_size, 1e-2) << "the effects must act in the sweep for the comparison to test them";
  RecordProperty("worst_abs_de", std::to_string(worst));
}

const EffectCombination effect_combinations[] = {
    {"roughness_on_glass_transition", "stainless-steel-32.5um", MinSeparation::glass_transition, ContactLaw::hertz,
     Damping::liggghts, 1.3, 0.0, 0.0, 0.0, 0.0, false},
    {"roughness_on_constant", "alumina-44um", MinSeparation::constant, ContactLaw::hertz, Damping::limited, 2.0, 0.0,
     0.0, 0.0, 0.0, false},
    {"ehd_on_glass_transition", "stainless-steel-smooth", MinSeparation::glass_transition, ContactLaw::hertz,
     Damping::liggghts, 0.0, 100.0, 0.0, 0.0, 0.0, false},
    {"ehd_on_constant", "chrome-steel-14um", MinSeparation::constant, ContactLaw::instantaneous, Damping::liggghts, 0.0,
     10.0, 0.0, 0.0, 0.0, false},
    {"edry_velocity_hertz", "stainless-steel-smooth", MinSeparation::glass_transition, ContactLaw::hertz,
     Damping::liggghts, 0.0, 0.0, 0.3, 0.0, 0.0, false},
    {"edry_velocity_limited", "alumina-44um", MinSeparation::constant, ContactLaw::hertz, Damping::limited, 0.0, 0.0,
     0.2, 0.0, 0.0, false},
    {"edry_velocity_instantaneous", "stainless-steel-32.5um", MinSeparation::max, ContactLaw::instantaneous,
     Damping::liggghts, 0.0, 0.0, 0.3, 0.0, 0.0, false},
    {"liquid_inertia_glass_transition", "alumina-smooth", MinSeparation::glass_transition, ContactLaw::hertz,
     Damping::liggghts, 0.0, 0.0, 0.0, 3.0, 0.0, true},
    {"liquid_inertia_kuwabara_kono", "stainless-steel-smooth", MinSeparation::glass_transition,
     ContactLaw::kuwabara_kono, Damping::liggghts, 0.0, 0.0, 0.0, 5.0, 0.0, true},
    {"bridge_stretch_glass_transition", "stainless-steel-smooth", MinSeparation::glass_transition, ContactLaw::hertz,
     Damping::liggghts, 0.0, 0.0, 0.0, 0.0, 3.0, false},
    {"bridge_stretch_constant_instantaneous", "alumina-44um", MinSeparation::constant, ContactLaw::instantaneous,
     Damping::liggghts, 0.0, 0.0, 0.0, 0.0, 10.0, true},
    {"all_five_max", "stainless-steel-32.5um", MinSeparation::max, ContactLaw::hertz, Damping::liggghts, 1.5, 5.0, 0.2,
     3.0, 2.0, true},
};

INSTANTIATE_TEST_SUITE_P(Effects, ReferenceAgainstClosedFormWithEffects, ::testing::ValuesIn(effect_combinations),
                         [](const ::testing::TestParamInfo<EffectCombination>& param_info) {
                           return std::string(param_info.param.name);
                         });

TEST(ClosedForm, EnnisTardosPfefferLimit) {
  // Reynolds law, constant h_a, instantaneous contact: St_c = (1 + 1/e_dry) ln(h0/h_a) exactly.
  Case c = preset("stainless-steel-14um");
  c.model.lubrication = Lubrication::reynolds;
  c.model.min_separation = MinSeparation::constant;
  c.model.contact = ContactLaw::instantaneous;
  const double St_c = (1 + 1 / c.restitution_dry) * std::log(c.liquid.film_thickness / c.model.roughness);
  EXPECT_TRUE(solve_closed_form(c, impact_speed(c, St_c * (1 + 1e-9))).rebound);
  EXPECT_FALSE(solve_closed_form(c, impact_speed(c, St_c * (1 - 1e-9))).rebound);
  // and e = e_dry (1 - ln(h0/h_a)/St) - ln(h0/h_a)/St above it
  const double L = std::log(c.liquid.film_thickness / c.model.roughness);
  EXPECT_NEAR(solve_closed_form(c, impact_speed(c, 30)).e, c.restitution_dry * (1 - L / 30) - L / 30, 1e-14);
}

TEST(ClosedForm, VeryLargeStokesNumbersAndTimeLimit) {
  Case c = preset("stainless-steel-smooth");
  c.liquid.viscosity = 1e-3;  // water: St ~ 1e4 per m/s
  c.model.min_separation = MinSeparation::constant;
  const double v0 = impact_speed(c, 5e4);
  EXPECT_NEAR(solve_closed_form(c, v0).e, solve_reference(c, v0).e, 1e-9);  // the reference's claimed accuracy
  c.model.time_limit = 0.2;
  EXPECT_THROW(solve_closed_form(c, v0), InputError);  // the closed form has no time
}

TEST(ClosedForm, EnergyAccountCloses) {
  const Case& c = preset("stainless-steel-smooth");
  for (double St : {0.5, 2.2, 3.0, 10.0}) {
    const Outcome o = solve_closed_form(c, impact_speed(c, St));
    EXPECT_NEAR(o.energy.relative_residual(), 0.0, 1e-13) << St;  // algebra only
  }
}
