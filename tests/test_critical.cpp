// Critical Stokes number: the reference solver's St_c agrees with the closed form's to 1e-9
// relative (the reference's claim), and with the Ennis-Tardos-Pfeffer formula in its limit.
#include <cmath>

#include <gtest/gtest.h>

#include "sweep/critical.hpp"
#include "src/presets.hpp"

using namespace pendular;

TEST(Critical, ReferenceAgreesWithClosedForm) {
  for (const char* name : {"stainless-steel-smooth", "chrome-steel-32.5um", "alumina-smooth", "alumina-44um"}) {
    for (MinSeparation crit : {MinSeparation::glass_transition, MinSeparation::constant, MinSeparation::max}) {
      Case c = preset(name);
      c.model.min_separation = crit;
      const CriticalResult ref = find_critical(c, SolverKind::reference);
      const CriticalResult exact = find_critical(c, SolverKind::closed_form);
      EXPECT_NEAR(ref.St_c, exact.St_c, 1e-9 * exact.St_c)
          << name << " " << to_string(crit);  // the reference's claimed accuracy
      EXPECT_GT(ref.solves, 3);
    }
  }
}

TEST(Critical, SmoothSteelAnchor) {
  const CriticalResult r = find_critical(preset("stainless-steel-smooth"), SolverKind::reference);
  EXPECT_NEAR(r.St_c, 2.3, 0.05);  // the seed: St_c ~ 2.3 with P_gt = 9 MPa
}

TEST(Critical, EnnisTardosPfefferFormula) {
  Case c = preset("stainless-steel-14um");
  c.model.lubrication = Lubrication::reynolds;
  c.model.min_separation = MinSeparation::constant;
  c.model.contact = ContactLaw::instantaneous;
  const double expected = (1 + 1 / c.restitution_dry) * std::log(c.liquid.film_thickness / c.model.roughness);
  EXPECT_NEAR(find_critical(c, SolverKind::reference).St_c, expected, 1e-9 * expected);
  EXPECT_NEAR(find_critical(c, SolverKind::closed_form).St_c, expected, 1e-11 * expected);
}
