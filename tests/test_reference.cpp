// The CVODE reference: conservation, the energy account, the event sequence, convergence with
// the tolerance, and the seed's sanity anchors.
#include <cmath>

#include <gtest/gtest.h>

#include "reference/closed_form.hpp"
#include "reference/reference_solver.hpp"
#include "src/presets.hpp"

using namespace pendular;

namespace {
Case with(const char* name, MinSeparation criterion, Lubrication law = Lubrication::davis,
          ContactLaw contact = ContactLaw::hertz, Damping damping = Damping::liggghts) {
  Case c = preset(name);
  c.model.min_separation = criterion;
  c.model.lubrication = law;
  c.model.contact = contact;
  c.model.damping = damping;
  return c;
}

std::vector<EventKind> kinds(const Outcome& o) {
  std::vector<EventKind> k;
  for (const EventRecord& e : o.events) k.push_back(e.kind);
  return k;
}
}  // namespace

TEST(Reference, SeedAnchorsForSmoothStainlessSteel) {
  // Seed: St_c ~ 2.3; e at v0 = 0.205 m/s is 0.41 measured, 0.39 from its SPH extrapolation.
  const Case c = preset("stainless-steel-smooth");
  const Outcome o = solve_reference(c, 0.205);
  EXPECT_NEAR(o.St, 3.07, 0.005);
  EXPECT_NEAR(o.e, 0.39, 0.01);
  EXPECT_TRUE(o.rebound);
}

TEST(Reference, EventSequenceOfARebound) {
  const Outcome o = solve_reference(preset("stainless-steel-smooth"), 0.3);
  const std::vector<EventKind> expected = {EventKind::film_contact, EventKind::switch_off,  EventKind::solid_contact,
                                           EventKind::max_overlap,  EventKind::contact_end, EventKind::switch_on,
                                           EventKind::separation};
  EXPECT_EQ(kinds(o), expected);
  EXPECT_NEAR(o.events.front().t, 0.0, 1e-15);    // film contact at t = 0 by construction
  EXPECT_NEAR(o.events.back().h, 168e-6, 1e-17);  // e is read at h = h0 (root to rounding)
  EXPECT_GT(o.contact_duration, 0.0);
  EXPECT_GT(o.max_overlap, 0.0);
  EXPECT_NEAR(o.closest_gap, o.events[1].h, 0.0);
}

TEST(Reference, ArrestOnTheWayInAndOnTheWayOut) {
  // Low St: the film stops the striker before it reaches h_min.
  const Outcome in =
      solve_reference(preset("stainless-steel-smooth"), impact_speed(preset("stainless-steel-smooth"), 0.3));
  EXPECT_FALSE(in.rebound);
  EXPECT_EQ(in.events.back().kind, EventKind::arrest);
  EXPECT_LT(in.signed_outcome, -1.0);
  // Just below St_c: contact, then arrest while separating.
  const Case c = preset("stainless-steel-smooth");
  const Outcome out = solve_reference(c, impact_speed(c, 2.2));
  EXPECT_FALSE(out.rebound);
  EXPECT_EQ(out.events.back().kind, EventKind::arrest);
  EXPECT_GT(out.signed_outcome, -1.0);
  EXPECT_LT(out.signed_outcome, 0.0);
}

TEST(Reference, MomentumIsConservedAndEnergyAccountCloses) {
  for (const char* name : {"stainless-steel-smooth", "chrome-steel-32.5um", "alumina-44um"}) {
    for (MinSeparation crit : {MinSeparation::constant, MinSeparation::glass_transition, MinSeparation::max}) {
      for (Damping damping : {Damping::liggghts, Damping::limited}) {
        for (double St : {1.0, 4.0, 15.0, 60.0}) {
          const Case c = with(name, crit, Lubrication::davis, ContactLaw::hertz, damping);
          const double v0 = impact_speed(c, St);
          const Outcome o = solve_reference(c, v0);
          const double m_i = mass(c.striker), m_j = mass(c.target);
          // momentum: exact in the model; CVODE keeps it to its tolerance times a few
          EXPECT_NEAR(m_i * o.v_striker_final + m_j * o.v_target_final, m_i * v0, 1e-10 * m_i * v0);
          // energy: kinetic energy lost = viscous work + contact dissipation, to ~10 rtol
          EXPECT_LT(std::abs(o.energy.relative_residual()), 1e-10) << name << " " << to_string(crit) << " St " << St;
        }
      }
    }
  }
}

TEST(Reference, ErrorFallsAsTheToleranceTightens) {
  Case c = preset("stainless-steel-smooth");
  const double v0 = 0.25;
  const double exact = solve_closed_form(c, v0).e;
  double previous = 1.0;
  for (double rtol : {1e-6, 1e-8, 1e-10, 1e-12}) {
    c.solver.rtol = rtol;
    const double err = std::abs(solve_reference(c, v0).e - exact);
    EXPECT_LT(err, 100 * rtol) << "rtol " << rtol;  // the error tracks the tolerance
    EXPECT_LT(err, previous) << "rtol " << rtol;
    previous = err;
  }
}

TEST(Reference, InstantaneousContactHasNoDuration) {
  const Case c =
      with("stainless-steel-smooth", MinSeparation::glass_transition, Lubrication::davis, ContactLaw::instantaneous);
  const Outcome o = solve_reference(c, 0.3);
  EXPECT_TRUE(o.rebound);
  EXPECT_EQ(o.contact_duration, 0.0);
  EXPECT_NEAR(o.e, solve_closed_form(c, 0.3).e, 1e-9);
}

TEST(Reference, TimeLimitStopsTheRun) {
  Case c = preset("stainless-steel-smooth");
  c.model.time_limit = 1e-4;  // far too short to get out of the film
  const Outcome o = solve_reference(c, 0.3);
  EXPECT_FALSE(o.rebound);
  EXPECT_EQ(o.events.back().kind, EventKind::time_limit);
  EXPECT_NEAR(o.t_final, 1e-4, 1e-15);
}

TEST(Reference, UnequalSpheres) {
  Case c = preset("stainless-steel-smooth");
  c.target.radius = 2 * c.striker.radius;
  const Outcome o = solve_reference(c, 0.4);
  EXPECT_NEAR(o.e, solve_closed_form(c, 0.4).e, 1e-9);  // the reference's claimed accuracy
  EXPECT_NEAR(o.v_target_final, solve_closed_form(c, 0.4).v_target_final, 1e-9);
}

// The a-priori Hertz bounds the input checks use (hertz_max_overlap, hertz_contact_time) are the
// elastic dry impact's: the reference solver's dry, undamped collision meets them.
TEST(Reference, DryElasticImpactMeetsTheHertzBoundsTheInputChecksUse) {
  for (const char* name : {"stainless-steel-smooth", "alumina-smooth"}) {
    Case c = preset(name);
    c.restitution_dry = 1.0;  // undamped: Hertz's elastic impact
    c.model.lubrication = Lubrication::none;
    for (double v0 : {0.05, 0.2, 2.0}) {
      const Outcome o = solve_reference(c, v0);
      // 1e-6: the overlap is a smooth maximum the solver resolves to its tolerance
      EXPECT_NEAR(o.max_overlap / hertz_max_overlap(c, v0), 1.0, 1e-6) << name << " v0 = " << v0;
      // 2e-4: Johnson's constant 2.868 is given to four digits
      EXPECT_NEAR(o.contact_duration / hertz_contact_time(c, v0), 1.0, 2e-4) << name << " v0 = " << v0;
    }
  }
}
