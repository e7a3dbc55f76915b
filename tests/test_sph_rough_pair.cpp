// The 3D rough pair's geometry (asperities on both spheres, central and interlocking), its
// lattice, and the solid contact on the tips: the parts with exact answers; and what the [sph]
// plan gives the fluid (its mass scaling) and the collision stage's physics.
#include <cmath>
#include <memory>
#include <numbers>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "pendular/errors.hpp"
#include "sph/collision_plan.hpp"
#include "sph/collision_walls.hpp"
#include "sph/rough_pair.hpp"
#include "src/case_io.hpp"
#include "src/collision_model.hpp"

namespace {

using namespace pendular;
using namespace pendular::sph;

constexpr double kRm = 32.5e-6, kPitch = 97.5e-6, kGap = 110e-6, kR = 12.7e-3;

RoughPairSpec pair_spec(Alignment alignment) {
  RoughPairSpec s{};
  s.fluid = {970.0, 3.0, 100.0};
  s.numerics.spacing = 16e-6;
  s.radius = kR;
  s.gap = kGap;
  s.domain_radius = 0.3e-3;
  s.speed = 0.288;
  s.asperity_radius = kRm;
  s.asperity_pitch = kPitch;
  s.alignment = alignment;
  s.mass = 1.0;
  return s;
}

/// The surface height of a sphere of radius R at horizontal distance r from its lowest point.
double sag(double r) { return kR - std::sqrt(kR * kR - r * r); }

// The asperities' tips: on the axis for the upper sphere (both alignments) and the central lower
// one, at (p/2, p/2) for the interlocking lower one; between them the sphere's own surface.
TEST(SphRoughPair, AsperityGeometry) {
  const AsperitySphere upper = upper_sphere(pair_spec(Alignment::central));
  EXPECT_NEAR(upper.signed_distance(Vec<3>(0.0, 0.0, 0.0), 0.0), kGap - kRm, 1e-12);           // the tip on the axis
  EXPECT_NEAR(upper.signed_distance(Vec<3>(0.0, 0.0, 0.0), -5e-6), kGap - kRm - 5e-6, 1e-12);  // moves with it
  // a point under the middle of a cell of four asperities sees the sphere (their flanks are further)
  const double m = 0.5 * kPitch;
  const Vec<3> below_trough(m, m, kGap + sag(std::sqrt(2.0) * m) - 10e-6);
  EXPECT_NEAR(upper.signed_distance(below_trough, 0.0), 10e-6, 1e-8);
  EXPECT_NEAR(upper.normal(below_trough, 0.0)[2], -1.0, 1e-3);  // the sphere's normal, downwards
  // the asperity of the grid node (p, 0): its centre on the surface, its tip r_m below it
  const Vec<3> under_node(kPitch, 0.0, kGap + sag(kPitch) - kRm - 2e-6);
  EXPECT_NEAR(upper.signed_distance(under_node, 0.0), 2e-6, 1e-9);
  const AsperitySphere lower_c = lower_sphere(pair_spec(Alignment::central));
  const AsperitySphere lower_i = lower_sphere(pair_spec(Alignment::interlocking));
  EXPECT_NEAR(lower_c.signed_distance(Vec<3>(0.0, 0.0, 0.0), 0.0), kGap - kRm, 1e-12);  // tip on tip
  // a trough on the axis: the nearest surface is the flank of the asperity at (-p/2, -p/2) (or its mirror images)
  EXPECT_NEAR(lower_i.signed_distance(Vec<3>(0.0, 0.0, 0.0), 0.0),
              std::hypot(std::sqrt(2.0) * m, kGap + sag(std::sqrt(2.0) * m)) - kRm, 1e-12);
  const double tip = -kGap - sag(std::sqrt(2.0) * m) + kRm;
  EXPECT_NEAR(lower_i.signed_distance(Vec<3>(m, m, tip + 3e-6), 0.0), 3e-6, 1e-9);
  EXPECT_NEAR(lower_i.normal(Vec<3>(m, m, tip + 3e-6), 0.0)[2], 1.0, 1e-12);
}

// The lattice: no fluid inside a wall, boundary particles only inside their own body and within
// the kernel support of its surface; the central eighth above the mirror z = 0, the interlocking
// quarter on both sides with twice the fluid.
TEST(SphRoughPair, Lattice) {
  for (Alignment a : {Alignment::central, Alignment::interlocking}) {
    const RoughPairSpec spec = pair_spec(a);
    const System<3> s = rough_sphere_pair_3d(spec);
    const AsperitySphere upper = upper_sphere(spec), lower = lower_sphere(spec);
    const bool central = a == Alignment::central;
    const double support = wall_layers(spec.numerics) * spec.numerics.spacing;
    std::size_t fluid = 0, walls[2] = {0, 0};
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      const Vec<3>& x = s.x[i];
      const double d_up = upper.signed_distance(x, 0.0), d_lo = central ? x[2] : lower.signed_distance(x, 0.0);
      if (central) {
        EXPECT_GT(x[2], 0.0);
      }
      if (s.body[i] < 0) {
        ++fluid;
        EXPECT_GT(d_up, 0.0) << x.transpose();
        EXPECT_GT(d_lo, 0.0) << x.transpose();
      } else {
        ++walls[s.body[i]];
        const double d = s.body[i] == 0 ? d_up : d_lo;
        EXPECT_LE(d, 0.0) << x.transpose();
        EXPECT_GT(d, -support) << x.transpose();
        EXPECT_NEAR(s.depth[i], -d, 1e-15);
      }
    }
    EXPECT_EQ(s.bodies.size(), central ? 1u : 2u);
    EXPECT_EQ(s.mirrors.size(), central ? 3u : 2u);
    EXPECT_GT(fluid, 1000u);
    EXPECT_GT(walls[0], 500u);
    if (!central) {
      EXPECT_NEAR(static_cast<double>(walls[1]) / walls[0], 1.0, 0.1);  // the same sphere, its grid shifted
    }
  }
}

// The solid contact acts on the tips' overlap: at a surface gap of 2 r_m (central) or r_m
// (interlocking) it begins, and the computed quarters of the two spheres get a quarter of the
// case's contact force each, equal and opposite.
TEST(SphRoughPair, ContactOnTheTips) {
  const std::string file = std::string(PENDULAR_SOURCE_DIR) + "/cases/sph-rough-3d.toml";
  std::vector<std::string> case_sets;
  for (const char* alignment : {"central", "interlocking"}) {
    const std::vector<std::string> sets = {"sph.spacing=30e-6", "sph.domain_radius=0.3e-3",
                                           std::string("sph.alignment=\"") + alignment + "\""};
    case_sets.clear();
    const SphSettings settings = read_sph_settings(file, sets, case_sets);
    const Case c = load_case(CaseSource{file, std::nullopt, case_sets});
    const SphRun run = plan(c, 0.288, settings);
    const bool central = std::string(alignment) == "central";
    EXPECT_DOUBLE_EQ(tip_reach(run), (central ? 2.0 : 1.0) * kRm);
    System<3> system = rough_sphere_pair_3d(run.pair3);
    auto removed = std::make_shared<long>(0);
    add_collision_physics(run, system, removed);
    ASSERT_TRUE(system.pair_contact);
    const CollisionModel model(c, 0.288);
    // each sphere moved 1 um past first contact, approaching at 0.1 m/s
    const double overlap = 2e-6, dz = 0.5 * (tip_reach(run) - overlap) - run.spec.gap;
    system.bodies[0].displacement[2] = dz;
    system.bodies[0].velocity[2] = -0.05;
    if (!central) {
      system.bodies[1].displacement[2] = -dz;
      system.bodies[1].velocity[2] = 0.05;
    }
    const PairMotion m = pair_motion(run, system.bodies);
    EXPECT_NEAR(m.gap, tip_reach(run) - overlap, 1e-15);
    EXPECT_NEAR(m.rate, -0.1, 1e-15);
    system.pair_contact(system.bodies);
    const double expected = 0.25 * model.contact_force(overlap, 0.1);
    EXPECT_GT(expected, 0.0);
    // the overlap is the difference of two gaps of ~100 um: exact to their rounding, 1e-10 relative
    EXPECT_NEAR(system.bodies[0].contact_force[2], expected, 1e-10 * expected);
    if (!central) {
      EXPECT_EQ(system.bodies[1].contact_force[2], -system.bodies[0].contact_force[2]);
    }
    // apart: no force
    system.bodies[0].displacement[2] = 0.0;
    if (!central) system.bodies[1].displacement[2] = 0.0;
    system.pair_contact(system.bodies);
    EXPECT_EQ(system.bodies[0].contact_force[2], 0.0);
  }
}

}  // namespace

namespace {

// The density scale k keeps the film's stiffness by default: the fluid's sound speed is
// c0_factor v0 / sqrt(k), and k is refused where that falls below 100 v0 ((600 / 100)^2 = 36);
// with mass_scaling = "sound-speed" the sound speed stays c0_factor v0 at any k.
TEST(SphMassScaling, StiffnessKeptUnlessSoundSpeedAsked) {
  const std::string file = std::string(PENDULAR_SOURCE_DIR) + "/cases/sph-seed.toml";
  auto planned = [&](const std::vector<std::string>& sets) {
    std::vector<std::string> case_sets;
    const SphSettings settings = read_sph_settings(file, sets, case_sets);
    return plan(load_case(CaseSource{file, std::nullopt, case_sets}), 0.205, settings);
  };
  EXPECT_NEAR(planned({"sph.density_scale=36"}).spec.fluid.sound_speed, 100.0 * 0.205, 1e-12);
  EXPECT_NEAR(planned({"sph.density_scale=4"}).spec.fluid.density, 4.0 * 970.0, 1e-9);
  EXPECT_NEAR(planned({"sph.density_scale=4"}).spec.fluid.sound_speed, 300.0 * 0.205, 1e-12);
  EXPECT_THROW(planned({"sph.density_scale=37"}), InputError);
  const SphRun kept = planned({"sph.density_scale=100", "sph.mass_scaling=\"sound-speed\""});
  EXPECT_NEAR(kept.spec.fluid.sound_speed, 600.0 * 0.205, 1e-12);
  EXPECT_NEAR(kept.spec.fluid.density, 100.0 * 970.0, 1e-9);
}

// An approach-stage run gets none of the collision stage's physics: no solid contact and no
// thin-film removal (the film is followed as it is until stop_gap).
TEST(SphCollisionPhysics, NoneForTheApproachStage) {
  const std::string file = std::string(PENDULAR_SOURCE_DIR) + "/cases/sph-seed.toml";
  for (const char* stage : {"approach", "collision"}) {
    std::vector<std::string> case_sets;
    const SphSettings settings = read_sph_settings(
        file, {"sph.spacing=21e-6", "sph.stop_gap=3", std::string("sph.stage=\"") + stage + "\""}, case_sets);
    const Case c = load_case(CaseSource{file, std::nullopt, case_sets});
    const SphRun run = plan(c, 0.205, settings);
    System<2> system = sphere_gap(run.spec);
    const bool had_keep = static_cast<bool>(system.keep_fluid);
    const Vec<2> inside_thin_film(1e-6, 1e-6);  // on the axis, a micrometre above the mid-plane
    add_collision_physics(run, system, std::make_shared<long>(0));
    const bool collision = std::string(stage) == "collision";
    EXPECT_EQ(static_cast<bool>(system.bodies[0].contact), collision) << stage;
    ASSERT_EQ(static_cast<bool>(system.keep_fluid), had_keep) << stage;
    // the thin film (the sphere moved to 5 um from the mid-plane, half a spacing is 10.5 um): removed
    // in the collision stage, kept on the approach
    system.bodies[0].displacement[1] = 5e-6 - run.spec.gap;
    EXPECT_EQ(system.keep_fluid(inside_thin_film, system.bodies), !collision) << stage;
  }
}

}  // namespace
