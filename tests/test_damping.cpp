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
