// SPH rungs 1-7 of the verification ladder, each at a small size against its analytic
// (or reference-solver) answer. The resolution studies behind the tolerances are in the README.
#include <algorithm>
#include <cstdio>
#include <cmath>
#include <numbers>
#include <random>

#include <omp.h>

#include <gtest/gtest.h>

#include "sph/crosscheck.hpp"
#include "sph/setups.hpp"
#include "sph/solver.hpp"
#include "sph/sph_references.hpp"

using namespace pendular::sph;
using std::numbers::pi;

namespace {

using ChannelFlow = ChannelUnits;

template <int D>
double poiseuille_error(int across) {
  const ChannelFlow f{across};
  ChannelSpec spec;
  spec.fluid = f.fluid();
  spec.numerics.spacing = f.dx();
  spec.across = across;
  spec.along = D == 3 ? 10 : 12;
  spec.body_acceleration = 8.0 * f.nu * f.u_max() / (f.width * f.width);
  Solver<D> s(channel<D>(spec));
  const double t = 1.5 * f.viscous_time();
  s.advance_to(t);
  return max_velocity_error(
      s, 0, 1, [&](double y) { return poiseuille_velocity(spec.body_acceleration, f.nu, f.width, y, t); }, f.u_max());
}

}  // namespace

// Rung 1: liquid at rest between walls stays at rest. From a lattice jittered by 2 % of a
// spacing with density noise of 0.1 % (acoustic noise to damp): spurious velocities below
// 1e-4 C0 after two viscous times, planar, 3D and r-z (a pipe). And under gravity (planar), from
// the hydrostatic density over a background pressure of 0.5 % rho C0^2, the balance holds
// (started from a uniform density, the closed box puts its top in tension, where WCSPH's tensile
// instability grows).
template <int D>
void jitter(System<D>& sys, double dx, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> shift(-0.02 * dx, 0.02 * dx), noise(-1e-3, 1e-3);
  for (std::size_t i = 0; i < sys.x.size(); ++i) {
    if (sys.body[i] >= 0) continue;
    for (int k = 0; k < D; ++k) sys.x[i][k] += shift(rng);
    sys.rho[i] *= 1.0 + noise(rng);
  }
}

template <int D>
void check_rest() {
  const ChannelFlow f{10};
  ChannelSpec spec;
  spec.fluid = f.fluid();
  spec.numerics.spacing = f.dx();
  spec.across = 10;
  spec.along = D == 3 ? 10 : 12;
  System<D> sys = channel<D>(spec);
  jitter(sys, f.dx(), 7);
  Solver<D> s(std::move(sys));
  s.advance_to(2.0 * f.viscous_time());
  EXPECT_LT(s.max_fluid_speed(), 1e-4 * f.c0());
}

TEST(SphRung1, ChannelAtRestPlanar) { check_rest<2>(); }
TEST(SphRung1, ChannelAtRest3D) { check_rest<3>(); }

TEST(SphRung1, PipeAtRestAxisymmetric) {
  const ChannelFlow f{10};
  PipeSpec spec;
  spec.fluid = f.fluid();
  spec.numerics.spacing = f.dx();
  spec.across = 10;
  System<2> sys = pipe(spec);
  jitter(sys, f.dx(), 11);
  Solver<2> s(std::move(sys));
  s.advance_to(2.0 * f.viscous_time());
  EXPECT_LT(s.max_fluid_speed(), 1e-4 * f.c0());
}

TEST(SphRung1, HydrostaticChannelPlanar) {
  const ChannelFlow f{10};
  ChannelSpec spec;
  spec.fluid = f.fluid();
  spec.numerics.spacing = f.dx();
  spec.across = 10;
  System<2> sys = channel<2>(spec);
  const double g = 0.01 * f.c0() * f.c0() / f.width;  // hydrostatic pressure 1 % of rho C0^2
  sys.body_acceleration[1] = -g;
  const TaitEquation eos = sys.eos();
  for (std::size_t i = 0; i < sys.x.size(); ++i) {
    if (sys.body[i] >= 0) continue;
    sys.rho[i] = eos.density(f.rho * g * (f.width - sys.x[i][1]) + 0.005 * f.rho * f.c0() * f.c0());
    sys.mass[i] *= sys.rho[i] / f.rho;
  }
  Solver<2> s(std::move(sys));
  s.advance_to(3.0 * f.viscous_time());
  EXPECT_LT(s.max_fluid_speed(), 1e-4 * f.c0());
  // the pressure gradient: a least-squares line through p(y)
  double sy = 0, sp = 0, syy = 0, syp = 0;
  const double n = static_cast<double>(s.fluid_count());
  for (std::size_t i = 0; i < s.fluid_count(); ++i) {
    const double y = s.position(i)[1], p = s.pressure(i);
    sy += y, sp += p, syy += y * y, syp += y * p;
  }
  const double slope = (n * syp - sy * sp) / (n * syy - sy * sy);
  EXPECT_NEAR(slope / (-f.rho * g), 1.0, 0.02);  // measured 1.0 % at 10 across
}

// Rung 2: transient planar Couette flow against the series solution (Morris et al. 1997).
TEST(SphRung2, TransientCouetteMatchesTheSeries) {
  const ChannelFlow f{20};
  ChannelSpec spec;
  spec.fluid = f.fluid();
  spec.numerics.spacing = f.dx();
  spec.across = 20;
  spec.upper_velocity = f.u_max();
  Solver<2> s(channel<2>(spec));
  for (double t : {0.02, 0.1, 0.5}) {
    s.advance_to(t * f.viscous_time());
    const double e = max_velocity_error(
        s, 0, 1, [&](double y) { return couette_velocity(f.u_max(), f.nu, f.width, y, s.time()); }, f.u_max());
    EXPECT_LT(e, 0.01) << "t = " << t << " L^2/nu";  // measured 0.1-0.5 % at 20 across
  }
}

// Rung 3: planar Poiseuille (body force), 3 % or better at 20 across, falling with resolution.
TEST(SphRung3, PoiseuillePlanarWithinThreePercentAtTwentyAcross) {
  const double e10 = poiseuille_error<2>(10), e20 = poiseuille_error<2>(20);
  std::printf("Poiseuille max error at 10, 20 across: %.4f %.4f\n", e10, e20);
  EXPECT_LT(e20, 0.03);
  EXPECT_LT(e20, e10);
}

TEST(SphRung3, PoiseuilleIn3D) {
  EXPECT_LT(poiseuille_error<3>(8), 0.05);  // coarse 3D channel; 2D gives 2.4 % at 8 across
}

// Rung 4: Hagen-Poiseuille pipe flow in r-z: the axis and the (1/r) du/dr term, no axis spike.
TEST(SphRung4, HagenPoiseuilleAxisymmetric) {
  const ChannelFlow f{20};
  PipeSpec spec;
  spec.fluid = f.fluid();
  spec.numerics.spacing = f.dx();
  spec.across = 20;
  spec.body_acceleration = 4.0 * f.nu * f.u_max() / (f.width * f.width);
  Solver<2> s(pipe(spec));
  const double t = 1.5 * f.viscous_time();
  s.advance_to(t);
  auto exact = [&](double r) { return hagen_poiseuille_velocity(spec.body_acceleration, f.nu, f.width, r, t); };
  EXPECT_LT(max_velocity_error(s, 1, 0, exact, f.u_max()), 0.03);
  double axis = 0.0;  // the column next to the axis
  for (std::size_t i = 0; i < s.fluid_count(); ++i) {
    if (s.position(i)[0] < f.dx()) axis = std::max(axis, std::abs(s.velocity(i)[1] - exact(s.position(i)[0])));
  }
  EXPECT_LT(axis / f.u_max(), 0.01);  // no spike: measured 0.3 % everywhere
}

namespace {

/// Force on the upper disk over Stefan's law, averaged while the gap passes `gap_over_dx`.
double stefan_ratio(int gap_over_dx) {
  const StefanCase c = stefan_case(gap_over_dx, 20.0);
  Solver<2> s(disks(c.spec));
  return mean_force_ratio(s, 1, c.settle_time, c.end_time, [&](double t) { return stefan_force(c.spec, t); });
}

}  // namespace

// Rung 5: squeeze film between parallel disks at prescribed speed against Stefan's law.
TEST(SphRung5, StefanSqueezeFilm) {
  const double at5 = stefan_ratio(5), at10 = stefan_ratio(10);
  std::printf("F / F_Stefan at h = 5, 10 dx: %.4f %.4f\n", at5, at10);
  EXPECT_NEAR(at5, 1.0, 0.10);
  EXPECT_NEAR(at10, 1.0, 0.05);
  EXPECT_LT(std::abs(at10 - 1.0), std::abs(at5 - 1.0));
}

// Rung 6: a sphere approaching a plane at prescribed speed against the truncated lubrication
// law F = 6 pi mu R^2 V / h (1 - h / h_c)^2 of the same domain, within 5 % at h = 10 spacings.
TEST(SphRung6, SphereApproachingAPlane) {
  const SphereGapCase c = sphere_plane_case(10);
  Solver<2> s(sphere_gap(c.spec));
  const double ratio =
      mean_force_ratio(s, 0, c.settle_time, c.end_time, [&](double t) { return truncated_force(c.spec, t); });
  std::printf("sphere-plane at h = 10 dx: F / F_truncated = %.4f\n", ratio);
  EXPECT_NEAR(ratio, 1.0, 0.05);
}

// 3D: the sphere-plane film on a quarter domain (mirrors x = 0, y = 0), smooth against the
// truncated law and the same film in r-z, and with a grid of asperities on the plane (what r-z
// cannot hold): the asperities narrow the film and raise the force.
TEST(SphSpatial, SpherePlaneSmoothAndRough) {
  auto measure = [](const RoughSphereCase& c) {
    Solver<3> s(sphere_gap_3d(c.spec));
    double sum = 0.0;
    long n = 0;
    s.advance_to(c.end_time, [&](const Solver<3>& sv) {
      if (sv.time() < c.settle_time) return;
      sum += 4.0 * sv.body(0).fluid_force[2] / truncated_force(c.same_in_rz, sv.time());  // four quarters
      ++n;
    });
    return sum / static_cast<double>(n);
  };
  const RoughSphereCase smooth = sphere_plane_3d_case(4, false);
  const double ratio_3d = measure(smooth);
  Solver<2> rz(sphere_gap(smooth.same_in_rz));
  const double ratio_rz = mean_force_ratio(rz, 0, smooth.settle_time, smooth.end_time,
                                           [&](double t) { return truncated_force(smooth.same_in_rz, t); });
  const double ratio_rough = measure(sphere_plane_3d_case(4, true));
  std::printf("F / F_truncated at h = 4 dx: 3D %.4f, r-z %.4f, 3D rough %.4f\n", ratio_3d, ratio_rz, ratio_rough);
  EXPECT_NEAR(ratio_3d, 1.0, 0.10);        // 4 spacings across the film: the resolution's limit
  EXPECT_NEAR(ratio_3d, ratio_rz, 0.08);   // the two geometries' lattices differ at 4 spacings
  EXPECT_GT(ratio_rough, 1.1 * ratio_3d);  // asperities 1.5 dx high (37 % of the gap) cover 20 % of it
}

// Rung 7: a free sphere decelerating through the film of two equal spheres (the mid-plane a
// mirror) against the reference solver with the same truncated law, while h >= 5 spacings.
TEST(SphRung7, FreeSphereFollowsTheReferenceTrajectory) {
  const FreeSphereCase c = free_sphere_case(8);
  Solver<2> s(sphere_gap(c.spec));
  const pendular::Case ref = reference_case(c);
  double worst_speed = 0.0, worst_gap = 0.0, end_speed = 0.0;
  for (int k = 1; k <= 10; ++k) {
    s.advance_to(0.1 * k * c.end_time);
    const FreeSphereState sph = free_sphere_state(c, s);
    const FreeSphereState reference = reference_state(ref, c, s.time());
    worst_speed = std::max(worst_speed, std::abs(sph.approach_speed - reference.approach_speed) / c.approach_speed);
    worst_gap = std::max(worst_gap, std::abs(sph.gap - reference.gap) / (2.0 * c.spec.gap - reference.gap));
    end_speed = reference.approach_speed;
    std::printf("t %.3e  gap %.4e / %.4e  speed %.5f / %.5f (sph / reference)\n", s.time(), sph.gap, reference.gap,
                sph.approach_speed, reference.approach_speed);
  }
  EXPECT_LT(end_speed, 0.85 * c.approach_speed);  // the film has taken a real part of the speed
  // measured 2.0 % of v0 at every resolution (h0 = 6..16 dx): the Stokes force's O(h / r*) excess
  // over the Reynolds law, not discretisation error (README, rung 7)
  EXPECT_LT(worst_speed, 0.03);
  EXPECT_LT(worst_gap, 0.03);  // of the distance closed; measured 1.7 %
}

// OpenMP: two and three threads give the one-thread run to the last digit (each particle's sums
// keep their order, and the bodies' forces are summed in particle order after the loop), so a
// run's digits do not depend on the machine's cores or load.
TEST(SphParallel, ThreadsReproduceOneToTheLastDigit) {
  const SphereGapCase c = sphere_plane_case(5);
  auto run = [&](int threads) {
    omp_set_num_threads(threads);
    Solver<2> s(sphere_gap(c.spec));
    for (int i = 0; i < 300; ++i) s.step();
    return s;
  };
  const Solver<2> one = run(1);
  for (int threads : {2, 3}) {
    const Solver<2> more = run(threads);
    ASSERT_EQ(one.particle_count(), more.particle_count());
    for (std::size_t i = 0; i < one.particle_count(); ++i) {
      ASSERT_EQ(one.position(i), more.position(i)) << threads << " threads, particle " << i;
      ASSERT_EQ(one.density(i), more.density(i)) << threads << " threads, particle " << i;
    }
    EXPECT_EQ(one.body(0).fluid_force, more.body(0).fluid_force) << threads << " threads";
  }
  omp_set_num_threads(1);
}

// A fluid particle that has left the model is removed in the step it leaves, not at the next
// neighbour-list build: otherwise when it goes, and with it e, depends on the list's skin (e at
// 20 um moved by 0.004 between skins of 0.08 and 0.25). Here the model ends at a level that rises
// from the plane ten times as fast as the sphere descends, sweeping through the film's lowest layers.
TEST(SphSolver, ParticlesLeaveInTheStepTheyLeaveTheModel) {
  const SphereGapCase c = sphere_plane_case(5);
  System<2> system = sphere_gap(c.spec);
  const auto keep = system.keep_fluid;
  ASSERT_TRUE(keep);
  const double dx = c.spec.numerics.spacing;
  auto level = [dx](const std::vector<RigidBody<2>>& bodies) { return 0.25 * dx - 10.0 * bodies[0].displacement[1]; };
  system.keep_fluid = [keep, level](const Vec<2>& x, const std::vector<RigidBody<2>>& bodies) {
    return keep(x, bodies) && x[1] > level(bodies);
  };
  long removed = 0;
  system.on_removed = [&removed](const Vec<2>&, const std::vector<RigidBody<2>>&) { ++removed; };
  Solver<2> s(std::move(system));
  const long at_start = removed;  // past the outlet at the start
  const auto& kept = s.system().keep_fluid;
  for (int step = 0; step < 400; ++step) {
    s.step();
    for (std::size_t i = 0; i < s.fluid_count(); ++i) {
      ASSERT_TRUE(kept(s.position(i), s.system().bodies)) << "step " << step << ", particle " << i;
    }
  }
  std::printf("removed %ld at the start, %ld in the run (level %.3g spacings)\n", at_start, removed - at_start,
              level(s.system().bodies) / dx);
  EXPECT_GT(removed, at_start + 10);  // the level swept through a layer of the film
  EXPECT_EQ(removed, s.statistics().removed);
}

// The cross-check's reference side: one solve sampled at many instants (CVODE's dense output)
// gives what a solve ended at each instant gives, within the reference's claimed accuracy.
TEST(SphCrossCheck, OneObservedReferenceSolveMatchesASolvePerInstant) {
  const FreeSphereCase c = free_sphere_case(8);
  const pendular::Case ref = reference_case(c);
  std::vector<double> times;
  for (int i = 1; i <= 8; ++i) times.push_back(i / 8.0 * c.end_time);
  const std::vector<FreeSphereState> all = reference_states(ref, c, times);
  ASSERT_EQ(all.size(), times.size());
  for (std::size_t k = 0; k < times.size(); ++k) {
    const FreeSphereState one = reference_state(ref, c, times[k]);
    // 1e-10: the reference's claimed accuracy (the interpolant is within CVODE's local error at rtol 1e-12)
    EXPECT_NEAR(all[k].gap, one.gap, 1e-10 * c.spec.gap) << "t = " << times[k];
    EXPECT_NEAR(all[k].approach_speed, one.approach_speed, 1e-10 * c.approach_speed) << "t = " << times[k];
  }
}

// A lone fluid particle next to its own mirror image (left alone on the mid-plane as a film parts):
// the normalised viscous term of that single pair, a vanishing distance apart, must not be stiffer
// than the step. Moving at 0.01 m/s along and across the plane, 0.05 spacings from it, it keeps a
// speed no larger than it started with at every step (without the floor on K its first step threw
// it off the plane at 77 m/s).
TEST(SphFlows, LoneParticleAtAMirrorStaysStable) {
  const ChannelUnits f{10};
  System<2> sys;
  sys.fluid = f.fluid();
  sys.numerics.spacing = f.dx();
  sys.mirrors.push_back({1, 0.0, +1});
  sys.add_fluid(Vec<2>(0.0, 0.05 * f.dx()), f.dx() * f.dx());
  sys.v[0] = Vec<2>(0.01, -0.01);
  Solver<2> s(std::move(sys));
  const double start = s.velocity(0).norm();
  double fastest = 0.0;
  for (int i = 0; i < 200; ++i) {
    s.step();
    fastest = std::max(fastest, s.velocity(0).norm());
  }
  EXPECT_TRUE(s.velocity(0).allFinite());
  EXPECT_LE(fastest, start * (1.0 + 1e-9));
}
