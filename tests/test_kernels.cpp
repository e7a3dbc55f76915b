// Force kernels against their formulas, limits and the closed-form integrals.
#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "src/kernels/contact.hpp"
#include "src/kernels/lubrication.hpp"
#include "src/kernels/min_separation.hpp"

using namespace pendular::kernels;

TEST(Hertz, ElasticForceIsFourThirdsYStarRootRDeltaToTheThreeHalves) {
  const HertzParams p{1.07e11, 6.35e-3, 0.034, liggghts_beta(0.9)};
  const double delta = 2e-6;
  const double expected = 4.0 / 3.0 * 1.07e11 * std::sqrt(6.35e-3) * std::pow(delta, 1.5);
  EXPECT_NEAR(hertz_force(p, delta, 0.0), expected, 1e-12 * expected);  // rounding only
}

TEST(Hertz, DampingOpposesTheOverlapRate) {
  const HertzParams p{1.07e11, 6.35e-3, 0.034, liggghts_beta(0.5)};
  EXPECT_GT(hertz_force(p, 1e-6, 0.1), hertz_force(p, 1e-6, 0.0));
  EXPECT_LT(hertz_force(p, 1e-6, -0.1), hertz_force(p, 1e-6, 0.0));
  EXPECT_LT(hertz_force(p, 1e-9, -0.5), 0.0);          // unclipped: attractive near the end
  EXPECT_EQ(hertz_force_limited(p, 1e-9, -0.5), 0.0);  // clipped at zero
}

TEST(Hertz, LiggghtsBeta) {
  EXPECT_EQ(liggghts_beta(1.0), 0.0);
  const double l = std::log(0.5);
  EXPECT_NEAR(liggghts_beta(0.5), l / std::sqrt(l * l + std::numbers::pi * std::numbers::pi), 1e-16);
}

TEST(Instantaneous, ReversesAndScales) { EXPECT_DOUBLE_EQ(instantaneous_rebound(0.8, 0.25), -0.2); }

TEST(Davis, FactorLimitsAndReynoldsLimit) {
  const double h0 = 168e-6;
  EXPECT_EQ(davis_factor(h0, h0), 0.0);
  EXPECT_NEAR(davis_factor(1e-12, h0), 1.0, 1e-7);
  const double h = 1e-9;  // h << h0: Davis -> Reynolds
  EXPECT_NEAR(davis_force(3, 6.35e-3, h0, h, 0.2) / reynolds_force(3, 6.35e-3, h, 0.2), 1.0, 3e-5);
  EXPECT_NEAR(reynolds_force(3, 6.35e-3, 1e-5, 0.2), 6 * std::numbers::pi * 3 * 6.35e-3 * 6.35e-3 * 0.2 / 1e-5, 1e-12);
}

TEST(Davis, IntegralIsTheAntiderivativeOfFactorOverU) {
  // dI/du = -f(u h0)/u. Central differences carry a truncation error d^2/6 |I'''| with
  // |I'''| <= 12/u^3 on (0, 1), plus rounding.
  EXPECT_EQ(davis_integral(1.0), 0.0);
  for (double u : {0.01, 0.1, 0.3, 0.5, 0.8, 0.95}) {
    const double d = 1e-4 * u;
    const double numeric = (davis_integral(u + d) - davis_integral(u - d)) / (2 * d);
    const double exact = -davis_factor(u, 1.0) / u;
    EXPECT_NEAR(numeric, exact, 2 * d * d / (u * u * u) + 1e-9 * std::abs(exact)) << "u = " << u;
  }
  EXPECT_NEAR(reynolds_integral(0.5), std::log(2.0), 1e-16);
}

TEST(Truncated, ForceTendsToReynoldsAndIntegralIsItsAntiderivative) {
  const double r = 6.35e-3, h = 20e-6;
  // a domain 1000 times wider than the contact zone: the truncation changes F by ~(2 r h)/R^2
  EXPECT_NEAR(truncated_force(3, r, 1.0, h, 0.2) / reynolds_force(3, r, h, 0.2), 1.0, 1e-6);
  // at the domain edge gap h_c = h + R^2/(2 r*), F = F_Reynolds (1 - h/h_c)^2
  const double R = 2e-3, hc = h + R * R / (2 * r);
  EXPECT_NEAR(truncated_force(3, r, R, h, 0.2), reynolds_force(3, r, h, 0.2) * (1 - h / hc) * (1 - h / hc), 1e-12);
  const double A = R * R / (2 * r * 168e-6);
  EXPECT_NEAR(truncated_integral(1.0, A), 0.0, 1e-15);
  for (double u : {0.01, 0.1, 0.5, 0.9}) {
    const double d = 1e-4 * u;
    const double numeric = (truncated_integral(u + d, A) - truncated_integral(u - d, A)) / (2 * d);
    const double f = A / (u + A);
    // dI/du = -f^2/u; central-difference truncation is below 1e-7 relative at this step
    EXPECT_NEAR(numeric, -f * f / u, 1e-7 * f * f / u) << u;
  }
}

TEST(MinSeparation, GlassTransitionGapIsEquationSeven) {
  const double h = glass_transition_gap(3.0, 6.35e-3, 0.2, 9e6);
  EXPECT_NEAR(h, std::sqrt(3 * 3.0 * 6.35e-3 * 0.2 / 9e6), 1e-20);
  // the central pressure 3 mu r* v / h^2 equals P_gt there
  EXPECT_NEAR(3 * 3.0 * 6.35e-3 * 0.2 / (h * h), 9e6, 1e-6);
  EXPECT_EQ(glass_transition_gap(3.0, 6.35e-3, -0.2, 9e6), h);
  EXPECT_EQ(max_criterion_gap(1e-6, h), h);
  EXPECT_EQ(max_criterion_gap(1e-3, h), 1e-3);
}
