// The catalogue of candidate effects, as model terms of the reference solver: each is
// the baseline at strength 0, tends to it continuously, has the limits its equation states, and
// changes the outcome the way its physics says; bad strengths and unknown ids are refused.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>

#include <gtest/gtest.h>

#include "reference/closed_form.hpp"
#include "sweep/critical.hpp"
#include "reference/reference_solver.hpp"
#include "src/case_io.hpp"
#include "src/collision_model.hpp"
#include "dem/dem.hpp"
#include "pendular/errors.hpp"
#include "src/presets.hpp"

using namespace pendular;
using std::numbers::pi;

namespace {

Case smooth_steel() { return preset("stainless-steel-smooth"); }
/// Smooth steel with a bridge 20 x gamma cos(0.3) strong and nothing else: no film law, an
/// instantaneous contact, so the outcome is the bridge's energy balance alone.
Case bridge_only(CapillaryForm form) {
  Case c = smooth_steel();
  c.model.lubrication = Lubrication::none;
  c.model.contact = ContactLaw::instantaneous;
  c.model.effects.capillary = 20.0;
  c.model.effects.contact_angle = 0.3;
  c.model.effects.capillary_form = form;
  return c;
}

std::string input_error(const std::vector<std::string>& sets) {
  try {
    load_case({std::nullopt, std::nullopt, sets});
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(Effects, RoughnessOnTheGlassTransitionBaselineIsTheMaxCriterion) {
  Case effect = smooth_steel();
  effect.model.effects.roughness = 5e-6;
  Case max_criterion = smooth_steel();
  max_criterion.model.min_separation = MinSeparation::max;
  max_criterion.model.roughness = 5e-6;
  for (double v0 : {0.05, 0.205, 0.6}) {
    EXPECT_NEAR(solve_reference(effect, v0).e, solve_reference(max_criterion, v0).e, 1e-12) << v0;
  }
}

TEST(Effects, BarusForceMatchesItsPressureIntegralAndItsLimits) {
  const double mu = 3.0, r = 6.35e-3, v = 0.2, alpha = 2e-8;
  const double hb = kernels::barus_gap(mu, r, v, alpha);
  EXPECT_NEAR(hb, std::sqrt(3.0 * alpha * mu * r * v), 1e-18);
  // F = 2 pi r* int_h^inf p dH with p = -ln(1 -+ alpha |q|) / alpha, q = 3 mu r* v / H^2, on approach
  // (viscosity grows) and on separation (tension: it falls); midpoint rule in u = h / H
  for (double sign : {1.0, -1.0}) {
    for (double h : {1.05 * hb, 2.0 * hb, 10.0 * hb}) {
      double integral = 0.0;
      const int n = 400000;
      for (int i = 0; i < n; ++i) {  // dH = -h du / u^2
        const double u = (i + 0.5) / n, H = h / u;
        const double q = 3.0 * mu * r * v / (H * H);
        integral += -std::log1p(-sign * alpha * q) / alpha * h / (u * u) / n;
      }
      EXPECT_NEAR(kernels::barus_force(mu, r, alpha, h, sign * v) / (2.0 * pi * r * integral), 1.0, 1e-8)
          << sign << " " << h / hb;
    }
  }
  // alpha -> 0: Reynolds both ways; continuous into its value at h_B, (2 pi r* / alpha) h_B ln 4
  for (double sign : {1.0, -1.0}) {
    EXPECT_NEAR(kernels::barus_force(mu, r, 1e-16, 50e-6, sign * v) / kernels::reynolds_force(mu, r, 50e-6, sign * v),
                1.0, 1e-9);
  }
  EXPECT_NEAR(kernels::barus_force(mu, r, alpha, hb * (1.0 + 1e-9), v) / (2.0 * pi * r / alpha * hb * std::log(4.0)),
              1.0, 1e-6);
  EXPECT_LT(kernels::barus_force(mu, r, alpha, 2.0 * hb, -v), 0.0);  // attractive on separation
}

TEST(Effects, BarusTendsToTheBaselineAndLocksTheFilm) {
  const Case base = smooth_steel();
  Case weak = base, strong = base;
  weak.model.effects.barus = 1e-15;
  strong.model.effects.barus = 5e-7;  // 1/alpha = 2 MPa < P_gt: h_B ~ 75 um against h_gt ~ 36 um
  const double e0 = solve_reference(base, 0.205).e;
  EXPECT_NEAR(solve_reference(weak, 0.205).e, e0, 1e-8);  // alpha p ~ 1e-9: tends to the baseline
  // a viscosity that grows with pressure locks the film earlier: a larger gap at switch-off
  EXPECT_GT(solve_reference(strong, 0.205).closest_gap, solve_reference(base, 0.205).closest_gap);
}

TEST(Effects, EhdSetsTheMinimumSeparation) {
  Case c = smooth_steel();
  c.model.min_separation = MinSeparation::constant;
  c.model.roughness = 1e-7;
  c.model.effects.ehd = 2.0;
  const CollisionModel m(c, 0.205);
  const double he =
      std::pow(4.0 * 0.205 * c.liquid.viscosity / (pi * effective_modulus(c)), 0.4) * std::pow(reduced_radius(c), 0.6);
  EXPECT_NEAR(m.min_separation(0.205), 2.0 * he, 1e-15);
  EXPECT_GT(2.0 * he, 1e-7);  // the EHD gap governs here
}

TEST(Effects, CavitationWeakensOnlyTheSeparatingFilm) {
  const double mu = 3.0, r = 6.35e-3, v = 0.1, pc = 1e5;
  const double hc = std::sqrt(3.0 * mu * r * v / pc);
  EXPECT_DOUBLE_EQ(kernels::cavitation_factor(mu, r, -v, pc, 2.0 * hc), 1.0);
  // the clipped force is 2 pi r* p_c (2 h_c - h)
  const double h = 0.3 * hc;
  EXPECT_NEAR(kernels::reynolds_force(mu, r, h, v) * kernels::cavitation_factor(mu, r, -v, pc, h),
              2.0 * pi * r * pc * (2.0 * hc - h), 1e-9 * 2.0 * pi * r * pc * hc);
  const Case base = smooth_steel();
  Case cav = base;
  cav.model.effects.cavitation = 1.0 / 1e5;  // p_c = 1 bar
  const Outcome a = solve_reference(base, 0.3), b = solve_reference(cav, 0.3);
  EXPECT_GT(b.e, a.e);                      // less suction on the way out
  EXPECT_EQ(a.max_overlap, b.max_overlap);  // the approach is untouched
  Case faint = base;
  faint.model.effects.cavitation = 1e-14;  // p_c = 1e14 Pa: never reached
  EXPECT_NEAR(solve_reference(faint, 0.3).e, a.e, 1e-10);
}

TEST(Effects, ShearThinningLowersTheFilmForceByCrossLaw) {
  const double r = 6.35e-3, v = 0.2, h = 20e-6, tau = 1e-5;
  // the wall shear rate 6 u / H of the mean radial speed u = a v / (2 H) at the film's
  // load-bearing radius a = sqrt(2 r* h), where the local gap is H = 2 h
  const double rim = std::sqrt(2.0 * r * h), H = 2.0 * h;
  const double rate = 6.0 * (rim * v / (2.0 * H)) / H;
  EXPECT_NEAR(kernels::shear_thinning_factor(tau, r, -v, h), 1.0 / (1.0 + tau * rate), 1e-15);
  EXPECT_DOUBLE_EQ(kernels::shear_thinning_factor(0.0, r, v, h), 1.0);
  const Case base = smooth_steel();
  Case thin = base;
  thin.model.effects.shear_thinning = tau;
  const Outcome a = solve_reference(base, 0.3), b = solve_reference(thin, 0.3);
  EXPECT_GT(b.e, a.e);                      // a thinner film dissipates less, both ways
  EXPECT_GT(b.max_overlap, a.max_overlap);  // and brakes less on the approach
  Case faint = base;
  faint.model.effects.shear_thinning = 1e-16;  // tau gamma_dot < 1e-7 down to a 0.1 um gap
  EXPECT_NEAR(solve_reference(faint, 0.3).e, a.e, 1e-7);
}

TEST(Effects, LiquidInertiaTakesItsShareOfTheSpeedOnFilmEntry) {
  Case c = smooth_steel();
  c.model.lubrication = Lubrication::none;
  c.model.contact = ContactLaw::instantaneous;
  c.model.effects.liquid_inertia = 2.0;
  const double loss =
      2.0 * c.liquid.density * pi * reduced_radius(c) * std::pow(c.liquid.film_thickness, 2) / reduced_mass(c);
  EXPECT_NEAR(solve_reference(c, 0.2).e, c.restitution_dry * (1.0 - loss), 1e-11);
}

TEST(Effects, DryRestitutionFallsWithImpactSpeed) {
  Case c = smooth_steel();
  c.model.lubrication = Lubrication::none;
  c.model.effects.edry_velocity = 0.3;
  c.model.effects.edry_reference_speed = 0.1;
  auto expected = [&](double v) { return c.restitution_dry * (1.0 - 0.3 * (std::pow(v, 0.2) - std::pow(0.1, 0.2))); };
  for (ContactLaw law : {ContactLaw::instantaneous, ContactLaw::hertz}) {
    c.model.contact = law;
    for (double v0 : {0.1, 0.4, 1.5}) {
      EXPECT_NEAR(solve_reference(c, v0).e, expected(v0), 1e-8) << v0;  // the Hertz damping realises e
    }
  }
  c.model.damping = Damping::limited;
  EXPECT_NEAR(solve_reference(c, 0.4).e, expected(0.4), 1e-8);
}

TEST(Effects, ParsedFromTheCaseAndRefusedWhereTheyCannotAct) {
  const Case c = load_case({std::nullopt, std::nullopt, {"model.effects.cavitation=1e-5", "model.effects.ehd=1.5"}});
  EXPECT_DOUBLE_EQ(c.model.effects.cavitation, 1e-5);
  EXPECT_DOUBLE_EQ(c.model.effects.ehd, 1.5);
  EXPECT_NE(input_error({"model.effects.magnetism=1"}).find("model.effects.magnetism"), std::string::npos);
  EXPECT_NE(input_error({"model.effects.contact-angle=2"}).find("model.effects.contact-angle = 2"), std::string::npos);
  EXPECT_NE(input_error({"model.effects.barus=-1e-8"}).find("model.effects.barus = -1e-08"), std::string::npos);
  EXPECT_NE(input_error({"model.effects.barus=1e-8", "model.lubrication=washino"}).find("barus"), std::string::npos);
  Case dem = smooth_steel();
  dem.model.effects.roughness = 1e-6;
  EXPECT_THROW(solve_dem(dem, 0.2), InputError);
  EXPECT_NO_THROW(solve_closed_form(dem, 0.2));  // a gap effect keeps the film's force
  dem.model.effects.cavitation = 1e-5;           // a film effect does not
  try {
    solve_closed_form(dem, 0.2);
    ADD_FAILURE() << "the closed form took a film effect";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("model.effects.cavitation"), std::string::npos) << e.what();
  }
}

namespace {

/// Work of the Willett bridge force from S = 0 to S = X: 2 pi R g lambda 2 sqrt(V / R)
/// int_0^{s(X)} ds / (1 + 2.1 s + 10 s^2), s = (X / 2) sqrt(R / V), in closed form (atan).
double capillary_work(double force_at_contact, double R, double V, double X) {
  const double s = 0.5 * X * std::sqrt(R / V), d = std::sqrt(40.0 - 2.1 * 2.1);
  const double integral = 2.0 / d * (std::atan((20.0 * s + 2.1) / d) - std::atan(2.1 / d));
  return force_at_contact * 2.0 * std::sqrt(V / R) * integral;
}

}  // namespace

TEST(Effects, CapillaryBridgeMatchesItsEnergyBalance) {
  // no film law, instantaneous contact: the bridge pulls the spheres in from h0 and holds them
  // back out to the rupture distance S_c = (1 + theta / 2) V^{1/3}, V = c_V pi r* h0^2
  Case c = bridge_only(CapillaryForm::willett);
  const double r = reduced_radius(c), R = 2.0 * r, m = reduced_mass(c), h0 = c.liquid.film_thickness;
  const double V = pi * r * h0 * h0, Sc = (1.0 + 0.15) * std::cbrt(V);
  const double F0 = 20.0 * 2.0 * pi * R * c.liquid.surface_tension * std::cos(0.3);
  EXPECT_NEAR(kernels::capillary_force(20.0, c.liquid.surface_tension, 0.3, r, V, 0.0), F0, 1e-12 * F0);
  const CollisionModel model(c, 0.1);
  EXPECT_NEAR(model.rupture_gap(), Sc, 1e-15);
  for (double v0 : {0.05, 0.1, 0.3}) {
    const double vc2 = v0 * v0 + 2.0 * capillary_work(F0, R, V, h0) / m;
    const double vf2 = c.restitution_dry * c.restitution_dry * vc2 - 2.0 * capillary_work(F0, R, V, Sc) / m;
    const Outcome o = solve_reference(c, v0);
    ASSERT_GT(vf2, 0.0);
    EXPECT_TRUE(o.rebound);
    EXPECT_EQ(o.events.back().kind, EventKind::rupture);
    EXPECT_NEAR(o.e, std::sqrt(vf2) / v0, 1e-9) << v0;
  }
}

TEST(Effects, RabinovichBridgeMatchesItsEnergyBalance) {
  // the fuller capillary form (synthetic truth): at contact Willett's F(0) plus the filling
  // angle's term 2 pi R gamma sin(a0) sin(theta + a0), a0^2 = k / R, k^2 = 2 V / (pi R); the
  // collision's energy balance with the work integrated here by Simpson on 2e5 steps
  Case c = bridge_only(CapillaryForm::rabinovich);
  const double r = reduced_radius(c), R = 2.0 * r, m = reduced_mass(c), h0 = c.liquid.film_thickness;
  const double V = pi * r * h0 * h0, Sc = (1.0 + 0.15) * std::cbrt(V), gamma = c.liquid.surface_tension;
  const double a0 = std::sqrt(std::sqrt(2.0 * V / (pi * R)) / R);
  const double F0 = 20.0 * 2.0 * pi * R * gamma * (std::cos(0.3) + std::sin(a0) * std::sin(0.3 + a0));
  auto force = [&](double S) { return kernels::capillary_force_rabinovich(20.0, gamma, 0.3, r, V, S); };
  EXPECT_NEAR(force(0.0), F0, 1e-12 * F0);
  EXPECT_GT(force(0.0), kernels::capillary_force(20.0, gamma, 0.3, r, V, 0.0));
  EXPECT_LT(force(Sc), force(0.5 * Sc));
  auto work = [&](double X) {
    const int n = 200000;
    double w = 0.0;
    for (int i = 0; i < n; ++i) {
      const double a = X * i / n, b = X * (i + 1) / n;
      w += (b - a) / 6.0 * (force(a) + 4.0 * force(0.5 * (a + b)) + force(b));
    }
    return w;
  };
  const double w_in = work(h0), w_out = work(Sc);
  for (double v0 : {0.05, 0.1, 0.3}) {
    const double vf2 = c.restitution_dry * c.restitution_dry * (v0 * v0 + 2.0 * w_in / m) - 2.0 * w_out / m;
    const Outcome o = solve_reference(c, v0);
    ASSERT_GT(vf2, 0.0);
    EXPECT_TRUE(o.rebound);
    // the model's work table: 2000 Simpson steps, linear between them (~1e-9 relative here)
    EXPECT_NEAR(o.e, std::sqrt(vf2) / v0, 1e-8) << v0;
  }
}

TEST(Effects, BridgeStretchHoldsTheSpheresBackPastTheFilm) {
  const Case base = smooth_steel();
  Case stretch = base;
  stretch.model.effects.bridge_stretch = 1.0;
  const Outcome a = solve_reference(base, 0.3), b = solve_reference(stretch, 0.3);
  EXPECT_LT(b.e, a.e);
  EXPECT_EQ(b.events.back().kind, EventKind::rupture);
  EXPECT_NEAR(b.gap_final, CollisionModel(stretch, 0.3).rupture_gap(), 1e-15);  // read at rupture
  Case faint = base;
  faint.model.effects.bridge_stretch = 1e-12;
  EXPECT_NEAR(solve_reference(faint, 0.3).e, a.e, 1e-9);  // tends to the baseline
}

TEST(Effects, EnergyAccountClosesWithEveryEffect) {
  Case c = smooth_steel();
  c.model.effects.capillary = 5.0;
  c.model.effects.bridge_stretch = 1.0;
  c.model.effects.liquid_inertia = 3.0;
  c.model.effects.cavitation = 1e-5;
  c.model.effects.barus = 1e-8;
  c.model.effects.ehd = 1.0;
  c.model.effects.edry_velocity = 0.2;
  c.model.effects.roughness = 2e-6;
  for (double v0 : {0.2, 0.6}) {
    const Outcome o = solve_reference(c, v0);
    EXPECT_LT(std::abs(o.energy.relative_residual()), 1e-9) << v0;  // film work includes capillary and entry
  }
}

TEST(Effects, ACapturedPairIsCalledAtOnce) {
  // a weak bridge at low speed: the pair would creep in against the film for ~1 s of model time
  Case c = smooth_steel();
  c.model.effects.capillary = 1.0;
  c.model.effects.roughness = 5e-6;
  const Outcome o = solve_reference(c, 0.1);
  EXPECT_FALSE(o.rebound);
  EXPECT_EQ(o.events.back().kind, EventKind::arrest);
  EXPECT_LT(o.stats.steps, 5000);  // 231 000 before the capture test
  // the capture test is a bound: it never stops a pair that gets away
  for (double v0 : {0.15, 0.2, 0.3}) {
    const Outcome r = solve_reference(c, v0);
    if (r.rebound) {
      EXPECT_EQ(r.events.back().kind, EventKind::rupture);
    }
  }
  const double volume = pi * reduced_radius(c) * std::pow(c.liquid.film_thickness, 2);
  EXPECT_NEAR(
      kernels::capillary_work(1.0, c.liquid.surface_tension, 0.0, reduced_radius(c), volume, 1e-4),
      [&] {  // the work against a midpoint sum of the force
        double w = 0.0;
        for (int i = 0; i < 100000; ++i) {
          w += kernels::capillary_force(1.0, c.liquid.surface_tension, 0.0, reduced_radius(c), volume,
                                        (i + 0.5) * 1e-9) *
               1e-9;
        }
        return w;
      }(),
      1e-9 * kernels::capillary_force(1.0, c.liquid.surface_tension, 0.0, reduced_radius(c), volume, 0.0) * 1e-4);
}

TEST(Effects, ABridgeCanHoldTheSpheresAndRaisesTheCriticalStokesNumber) {
  Case c = smooth_steel();
  c.model.effects.capillary = 50.0;
  const Outcome stuck = solve_reference(c, 0.02);
  EXPECT_FALSE(stuck.rebound);
  EXPECT_EQ(stuck.e, 0.0);
  EXPECT_LT(stuck.signed_outcome, 0.0);  // short of the rupture distance, where e would be read
  const double with_bridge = find_critical(c, SolverKind::reference, 1e-9).St_c;
  const double without = find_critical(smooth_steel(), SolverKind::reference, 1e-9).St_c;
  EXPECT_GT(with_bridge, without * 1.01);
  // at St_c the outcome changes sign: just above it the bridge breaks, just below it holds
  EXPECT_TRUE(solve_reference(c, impact_speed(c, with_bridge * 1.001)).rebound);
  EXPECT_FALSE(solve_reference(c, impact_speed(c, with_bridge * 0.999)).rebound);
}

TEST(Effects, AnAllZeroTableIsTheBaselineBitForBit) {
  const std::string path = (std::filesystem::temp_directory_path() / "pendular_effects_zero.toml").string();
  {
    std::ofstream f(path);
    f << "[sphere]\nradius = 12.7e-3\ndensity = 7960.0\nyoungs_modulus = 200e9\npoisson_ratio = 0.265\n"
         "restitution_dry = 0.9\n[liquid]\nviscosity = 3.0\nfilm_thickness = 168e-6\nsurface_tension = 0.021\n"
         "density = 970.0\n[model.effects]\nroughness = 0.0\ncapillary = 0\nbarus = 0\nehd = 0\n"
         "edry-velocity = 0\ncavitation = 0\nbridge-stretch = 0\nliquid-inertia = 0\nshear-thinning = 0\n";
  }
  const Case from_file = load_case({path, std::nullopt, {}});
  EXPECT_FALSE(from_file.model.effects.any());
  const Outcome a = solve_reference(from_file, 0.205), b = solve_reference(smooth_steel(), 0.205);
  EXPECT_EQ(a.e, b.e);
  EXPECT_EQ(a.events.size(), b.events.size());
  std::ofstream(path, std::ios::app) << "ehd = 1.5\n";  // the same key twice is a TOML error
  EXPECT_THROW(load_case({path, std::nullopt, {}}), InputError);
}
