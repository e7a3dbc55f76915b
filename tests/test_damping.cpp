// Dry restitution: `liggghts` damping realises the input e exactly, `limited` after calibration.
#include <cmath>

#include <gtest/gtest.h>

#include "reference/reference_solver.hpp"
#include "src/damping_calibration.hpp"
#include "src/kernels/contact.hpp"
#include "src/presets.hpp"

using namespace pendular;

namespace {
const double restitutions[] = {0.05, 0.1, 0.22, 0.3, 0.5, 0.65, 0.8, 0.9, 0.95, 0.99};

/// A dry collision (no film) of the steel preset through the full reference solver.
double realised_by_reference(double e_dry, Damping damping, double v0) {
  Case c = preset("stainless-steel-smooth");
  c.restitution_dry = e_dry;
  c.model.damping = damping;
  c.model.lubrication = Lubrication::none;
  return solve_reference(c, v0).e;
}
}  // namespace

TEST(Damping, LiggghtsModeRealisesTheInputExactly) {
  for (double e : restitutions) {
    // 1e-9: the accuracy the reference claims; the dimensionless rk8pd solve reaches ~1e-12.
    EXPECT_NEAR(realised_restitution(kernels::liggghts_beta(e), false), e, 1e-9) << "e = " << e;
  }
}

TEST(Damping, ClippingRaisesTheRestitution) {
  // The observation of docs/model.md: 0.5 -> about 0.55 when clipped.
  EXPECT_NEAR(realised_restitution(kernels::liggghts_beta(0.5), true), 0.55, 0.005);
}

TEST(Damping, LimitedModeIsCalibratedToEDry) {
  for (double e : restitutions) {
    const double beta = limited_beta(e);
    EXPECT_LT(beta, kernels::liggghts_beta(e));                             // clipping needs more damping
    EXPECT_NEAR(realised_restitution(beta, true), e, 1e-9) << "e = " << e;  // the reference's claimed accuracy
  }
}

TEST(Damping, ReferenceSolverRealisesEDryInBothModesAtEverySpeed) {
  for (double e : {0.05, 0.5, 0.9, 0.99}) {
    for (double v0 : {0.01, 0.3, 3.0}) {
      // 1e-9: the reference's claimed accuracy; also shows the restitution does not depend on the speed.
      EXPECT_NEAR(realised_by_reference(e, Damping::liggghts, v0), e, 1e-9) << e << " at " << v0;
      EXPECT_NEAR(realised_by_reference(e, Damping::limited, v0), e, 1e-9) << e << " at " << v0;
    }
  }
}

// Kuwabara-Kono: calibrated so that the full reference solver realises e_dry at the stated speed,
// in both damping modes; below and above it e rises and falls, as 1 - e ~ v^{1/5} to first order.
TEST(KuwabaraKono, CalibratedToEDryAtTheStatedSpeed) {
  for (double e : {0.3, 0.66, 0.9}) {
    for (Damping damping : {Damping::liggghts, Damping::limited}) {
      Case c = preset("stainless-steel-smooth");
      c.restitution_dry = e;
      c.model.contact = ContactLaw::kuwabara_kono;
      c.model.damping = damping;
      c.model.lubrication = Lubrication::none;
      c.model.kuwabara_kono_speed = 0.3;
      // 1e-9: the reference's claimed accuracy (the calibration solves to 1e-13)
      EXPECT_NEAR(solve_reference(c, 0.3).e, e, 1e-9) << e;
      EXPECT_NEAR(contact_restitution(c, 0.3), e, 1e-12) << e;
      const double slow = solve_reference(c, 0.03).e, fast = solve_reference(c, 3.0).e;
      EXPECT_GT(slow, e);
      EXPECT_LT(fast, e);
      EXPECT_NEAR(slow, contact_restitution(c, 0.03), 1e-9);  // the closed form's dry restitution
    }
  }
}

// The small-dissipation limit of the dimensionless contact: 1 - e = C1 (3/2) A (K / m*)^{2/5} v^{1/5}
// with C1 = 1.15344 (Ramirez, Poeschel, Brilliantov & Schwager 1999, Phys. Rev. E 60, 4465), and
// that variable is b = (3/2) A / T; the next order is O(b^2) (relative O(b): 2e-3 covers b <= 3e-4
// with room).
TEST(KuwabaraKono, SmallDissipationLimit) {
  for (double b : {1e-4, 3e-4}) {
    const double one_minus_e = 1.0 - kuwabara_kono_restitution(b, false);
    EXPECT_NEAR(one_minus_e / b, 1.15344, 2e-3) << b;
  }
}
