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

class ReferenceAgainstClosedForm : public ::testing::TestWithParam<Combination> {};

TEST_P(ReferenceAgainstClosedForm, SweepOverStokesNumber) {
  const Combination& k = GetParam();
  Case c = preset(k.preset);
  c.model.lubrication = k.law;
  c.model.min_separation = k.criterion;
  c.model.contact = k.contact;
  c.model.damping = k.damping;
  c.model.domain_radius = 2e-3;  // used by the truncated law only
  const int n = 24;
  double worst = 0.0;
  for (int i = 0; i < n; ++i) {
    const double St = 0.3 * std::pow(100.0 / 0.3, i / double(n - 1));
    const double v0 = impact_speed(c, St);
    const Outcome ref = solve_reference(c, v0);
    const Outcome exact = solve_closed_form(c, v0);
    EXPECT_EQ(ref.rebound, exact.rebound) << "St " << St;
    EXPECT_NEAR(ref.e, exact.e, 1e-9) << "St " << St;  // the reference's claimed accuracy
    worst = std::max(worst, std::abs(ref.e - exact.e));
  }
  RecordProperty("worst_abs_de", std::to_string(worst));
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
