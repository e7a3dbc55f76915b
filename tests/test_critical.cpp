// Critical Stokes number: the reference solver's St_c agrees with the closed form's to 1e-9
// relative (the reference's claim), and with the Ennis-Tardos-Pfeffer formula in its limit; at
// low P_gt, where the switch-off appears by tangency, St_c and e just above it too.
#include <cmath>
#include <random>
#include <string>

#include <gtest/gtest.h>

#include "reference/closed_form.hpp"
#include "reference/reference_solver.hpp"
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

// Low glass-transition pressures, where h_gt(v) is comparable to the film and falls with the
// speed almost as fast as the gap does: near St_c the switch-off appears by tangency, as a
// narrow dip of h - h_gt(v) below zero that a step can cover. Drawn cases (fixed seed, both
// criteria that use P_gt): St_c and e just above it against the closed form.
TEST(Critical, LowGlassTransitionPressureSwitchOffByTangency) {
  std::mt19937_64 rng(20261221);
  auto uniform = [&](double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); };
  auto log_uniform = [&](double lo, double hi) { return std::exp(uniform(std::log(lo), std::log(hi))); };
  int rebounds_checked = 0;
  for (int draw = 0; draw < 24; ++draw) {
    Case c = preset("stainless-steel-smooth");
    c.name = "low-pgt-" + std::to_string(draw);
    Sphere s;
    s.radius = log_uniform(1e-3, 8e-3);
    s.density = uniform(1500.0, 8500.0);
    s.youngs_modulus = log_uniform(5e10, 4e11);
    s.poisson_ratio = uniform(0.2, 0.45);
    c.striker = c.target = s;
    c.restitution_dry = uniform(0.6, 0.95);
    c.liquid.viscosity = log_uniform(0.1, 3.0);
    c.liquid.film_thickness = log_uniform(10e-6, 200e-6);
    c.model.glass_transition_pressure = log_uniform(1e5, 2e6);
    c.model.min_separation = draw % 2 == 0 ? MinSeparation::glass_transition : MinSeparation::max;
    c.model.roughness = uniform(0.01, 0.05) * c.liquid.film_thickness;
    validate(c);
    const CriticalResult ref = find_critical(c, SolverKind::reference);
    const CriticalResult exact = find_critical(c, SolverKind::closed_form);
    // the reference's claimed accuracy; it wandered between 1e-6 and 2e-4 before dips were watched
    EXPECT_NEAR(ref.St_c, exact.St_c, 1e-9 * exact.St_c) << c.name;
    for (double above : {1e-7, 1e-5, 1e-3}) {
      const double v0 = impact_speed(c, exact.St_c * (1.0 + above));
      const Outcome r = solve_reference(c, v0), x = solve_closed_form(c, v0);
      EXPECT_EQ(outcome_label(r), outcome_label(x)) << c.name << " St_c (1 + " << above << ")";
      EXPECT_NEAR(r.e, x.e, 1e-9) << c.name << " St_c (1 + " << above << ")";  // the reference's claim
      rebounds_checked += x.e > 0.0 ? 1 : 0;
    }
  }
  EXPECT_GT(rebounds_checked, 48);  // most points just above St_c rebound: the family tests the jump
}
