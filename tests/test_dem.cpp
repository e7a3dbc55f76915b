// The fixed-step DEM against the reference: convergence as dt -> 0 for every model combination,
// with the observed orders (plain: at least first, event-aware: second), and its read-outs.
#include <cmath>
#include <cstdio>
#include <string>

#include <gtest/gtest.h>

#include "reference/reference_solver.hpp"
#include "dem/dem.hpp"
#include "pendular/errors.hpp"
#include "src/presets.hpp"

using namespace pendular;

namespace {

struct Combination {
  Lubrication law;
  MinSeparation criterion;
  ContactLaw contact;
  Damping damping;
};

Case make_case(const Combination& k) {
  Case c = preset("stainless-steel-smooth");
  c.model.lubrication = k.law;
  c.model.min_separation = k.criterion;
  c.model.contact = k.contact;
  c.model.damping = k.damping;
  c.model.roughness = 10e-6;
  c.solver.dem.readout = DemReadout::film_exit;
  return c;
}

/// Mean |e_DEM - e_ref| over eight Stokes numbers from 20 to 60 (the plain scheme's error
/// depends on where the switches fall in the step grid; the mean smooths that out).
double mean_error(Case c, DemScheme scheme, double dt) {
  c.solver.dem.scheme = scheme;
  c.solver.dem.dt = dt;
  double sum = 0.0;
  const int n = 8;
  for (int i = 0; i < n; ++i) {
    const double v0 = impact_speed(c, 20.0 * std::pow(3.0, i / double(n - 1)));
    sum += std::abs(solve_dem(c, v0).e - solve_reference(c, v0).e);
  }
  return sum / n;
}

/// Least-squares slope of log(error) against log(dt).
double fitted_order(Case c, DemScheme scheme, std::initializer_list<double> steps) {
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (double dt : steps) {
    const double x = std::log(dt), y = std::log(mean_error(c, scheme, dt));
    sx += x;
    sy += y;
    sxx += x * x;
    sxy += x * y;
  }
  const double n = static_cast<double>(steps.size());
  return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

std::string name_of(const Combination& k) {
  std::string n = std::string(to_string(k.law)) + "_" + std::string(to_string(k.criterion)) + "_" +
                  std::string(to_string(k.contact)) + "_" + std::string(to_string(k.damping));
  for (char& ch : n) {
    if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
  }
  return n;
}

}  // namespace

class DemConvergence : public ::testing::TestWithParam<Combination> {};

TEST_P(DemConvergence, ObservedOrders) {
  const Case c = make_case(GetParam());
  const double plain_order = fitted_order(c, DemScheme::plain, {1.6e-7, 8e-8, 4e-8, 2e-8, 1e-8, 5e-9});
  const double aware_order = fitted_order(c, DemScheme::event_aware, {8e-8, 4e-8, 2e-8, 1e-8});
  const double aware_fine = mean_error(c, DemScheme::event_aware, 1e-8);
  std::printf("%-50s plain order %.2f   event-aware order %.2f (mean |de| %.1e at dt = 1e-8 s)\n",
              name_of(GetParam()).c_str(), plain_order, aware_order, aware_fine);
  RecordProperty("plain_order", std::to_string(plain_order));
  RecordProperty("event_aware_order", std::to_string(aware_order));
  // plain: first order, with scatter from where the switches fall in the step grid
  EXPECT_GT(plain_order, 0.85);
  // event-aware: second order; the fit over a factor 8 in dt is good to a few hundredths
  EXPECT_NEAR(aware_order, 2.0, 0.1);
  EXPECT_LT(aware_fine, 1e-7);  // at the seed's dt the event-aware error is below 1e-7
}

const Combination combinations[] = {
    {Lubrication::davis, MinSeparation::glass_transition, ContactLaw::hertz, Damping::liggghts},
    {Lubrication::davis, MinSeparation::constant, ContactLaw::hertz, Damping::liggghts},
    {Lubrication::davis, MinSeparation::max, ContactLaw::hertz, Damping::limited},
    {Lubrication::davis, MinSeparation::glass_transition, ContactLaw::instantaneous, Damping::liggghts},
    {Lubrication::davis, MinSeparation::glass_transition, ContactLaw::kuwabara_kono, Damping::liggghts},
    {Lubrication::reynolds, MinSeparation::constant, ContactLaw::kuwabara_kono, Damping::limited},
    {Lubrication::reynolds, MinSeparation::glass_transition, ContactLaw::hertz, Damping::limited},
    {Lubrication::reynolds, MinSeparation::constant, ContactLaw::instantaneous, Damping::liggghts},
    {Lubrication::reynolds, MinSeparation::max, ContactLaw::hertz, Damping::liggghts},
    {Lubrication::washino, MinSeparation::constant, ContactLaw::hertz, Damping::liggghts},
    {Lubrication::washino, MinSeparation::glass_transition, ContactLaw::hertz, Damping::limited},
    {Lubrication::washino, MinSeparation::max, ContactLaw::instantaneous, Damping::liggghts},
    {Lubrication::none, MinSeparation::constant, ContactLaw::hertz, Damping::liggghts},
    {Lubrication::none, MinSeparation::constant, ContactLaw::hertz, Damping::limited},
};

INSTANTIATE_TEST_SUITE_P(Models, DemConvergence, ::testing::ValuesIn(combinations),
                         [](const ::testing::TestParamInfo<Combination>& p) { return name_of(p.param); });

TEST(DemReadout, PaperAndFilmExitAgreeOnAReboundAtTheSeedsStride) {
  Case c = preset("stainless-steel-smooth");
  const double v0 = 0.3;
  c.solver.dem.readout = DemReadout::paper;
  const Outcome paper = solve_dem(c, v0);
  c.solver.dem.readout = DemReadout::film_exit;
  const Outcome exit = solve_dem(c, v0);
  ASSERT_TRUE(paper.rebound && exit.rebound);
  // after the film exit no force acts, so the speed read at the next output instant is the
  // exit speed up to the last step's rounding
  EXPECT_NEAR(paper.e, exit.e, 1e-12);
  EXPECT_GE(paper.t_final, exit.t_final);
  EXPECT_LE(paper.t_final - exit.t_final, c.solver.dem.stride * c.solver.dem.dt);
}

TEST(DemReadout, PaperReadsAgglomeratesFromTheFinalVelocities) {
  Case c = preset("stainless-steel-smooth");
  c.solver.dem.t_end = 2e-3;               // short, to keep the test fast
  const double v0 = impact_speed(c, 2.0);  // below St_c = 2.28
  c.solver.dem.readout = DemReadout::paper;
  const Outcome paper = solve_dem(c, v0);
  EXPECT_FALSE(paper.rebound);
  EXPECT_EQ(paper.events.back().kind, EventKind::time_limit);
  EXPECT_NEAR(paper.e, (paper.v_target_final - paper.v_striker_final) / v0, 1e-15);
  c.solver.dem.readout = DemReadout::film_exit;
  c.solver.dem.t_end = 0.2;
  const Outcome exit = solve_dem(c, v0);
  EXPECT_FALSE(exit.rebound);
  EXPECT_EQ(exit.e, 0.0);
}

TEST(Dem, PlainWashinoMatchesTheReferenceAtTheSeedsStep) {
  Case c = preset("stainless-steel-smooth");
  c.model.lubrication = Lubrication::washino;
  c.model.min_separation = MinSeparation::constant;
  c.model.roughness = 10e-6;
  const double v0 = impact_speed(c, 20.0);
  // first-order scheme at dt = 1e-8 s: |de| ~ 1e-5 here (see the convergence study)
  EXPECT_NEAR(solve_dem(c, v0).e, solve_reference(c, v0).e, 5e-5);
}

TEST(Dem, OverdampedWashinoContactEndsAsArrestInBothSchemes) {
  // washino with h_min = 1 um: c v / h_min overdamps the rebound, the overlap only creeps back
  Case c = preset("stainless-steel-smooth");
  c.model.lubrication = Lubrication::washino;
  c.model.min_separation = MinSeparation::constant;
  const double v0 = impact_speed(c, 10.0);
  EXPECT_FALSE(solve_reference(c, v0).rebound);
  for (DemScheme scheme : {DemScheme::plain, DemScheme::event_aware}) {
    c.solver.dem.scheme = scheme;
    c.solver.dem.readout = DemReadout::film_exit;
    const Outcome o = solve_dem(c, v0);
    EXPECT_FALSE(o.rebound);
    EXPECT_EQ(o.events.back().kind, EventKind::arrest);
  }
}

TEST(Dem, InstantaneousDryReboundIsReadByThePaperReadout) {
  Case c = preset("stainless-steel-smooth");
  c.model.contact = ContactLaw::instantaneous;
  c.model.lubrication = Lubrication::none;
  for (DemScheme scheme : {DemScheme::plain, DemScheme::event_aware}) {
    c.solver.dem.scheme = scheme;
    const Outcome o = solve_dem(c, 0.2);
    EXPECT_TRUE(o.rebound);
    EXPECT_NEAR(o.e, 0.9, 1e-12);  // the impulse is exact; free flight otherwise
  }
}

TEST(Dem, BadSettingsAreBadInput) {
  Case c = preset("stainless-steel-smooth");
  c.solver.dem.dt = 0.0;
  EXPECT_THROW(validate(c), InputError);
  c.solver.dem.dt = 1e-8;
  c.solver.dem.stride = 0;
  EXPECT_THROW(validate(c), InputError);
}
