// The compressible Reynolds film: its incompressible limit against the reference solver's rigid
// film, its convergence in the grid, how the liquid's stiffness moves the closest approach and the
// recoil, the Tait state it reports, and its refusals.
#include <cmath>
#include <limits>
#include <string>

#include <gtest/gtest.h>

#include "pendular/errors.hpp"
#include "reference/compressible_film.hpp"
#include "reference/reference_solver.hpp"
#include "src/case_io.hpp"

using namespace pendular;

namespace {

constexpr double v0 = 0.205;  // the seed's smooth pair at St = 3.07

Case seed_pair() { return load_case({std::string(PENDULAR_SOURCE_DIR) + "/cases/sph-seed.toml", {}, {}}); }

/// Tait's B of the oil at a sound speed of `factor` v0.
double stiffness(const Case& c, double factor) {
  const double C0 = factor * v0;
  return c.liquid.density * C0 * C0 / 7.0;
}

}  // namespace

// Stiff enough that the density changes by 1e-4, on the lubrication laws' parabolic profile, the
// film is the truncated law's rigid film: the same closest approach as the reference solver's
// (h_min 1 nm, no contact), within 2e-3 (7e-4 measured, the same at 400 cells and at 1e6 v0: the
// pair creeps towards its stop, and the two solvers end the creep by their own arrest rules).
TEST(CompressibleFilm, StiffLimitIsTheRigidTruncatedFilm) {
  Case c = seed_pair();
  CompressibleFilmSpec s = compressible_film_of(c, stiffness(c, 1e5));
  s.exact_profile = false;
  const CompressibleFilmResult film = solve_compressible_film(s, v0);
  c.model.min_separation = MinSeparation::constant;
  c.model.roughness = 1e-9;
  const Outcome rigid = solve_reference(c, v0);
  EXPECT_EQ(film.outcome, "agglomerated");
  EXPECT_EQ(outcome_label(rigid), "agglomerated");
  EXPECT_NEAR(film.closest_gap / rigid.closest_gap, 1.0, 2e-3) << film.closest_gap << " " << rigid.closest_gap;
  EXPECT_LT(film.peak_density_ratio, 1.0 + 2e-4);
}

// At the seed's C0 = 600 v0 the closest gap converges in the grid: the change from 100 to 200
// cells is below a third of that from 50 to 100 (second order would give a quarter), and below
// 1e-3 of the gap.
TEST(CompressibleFilm, ConvergesInTheGrid) {
  const Case c = seed_pair();
  CompressibleFilmSpec s = compressible_film_of(c, stiffness(c, 600));
  s.cavitation_pressure = -101325.0;
  double gap[3];
  for (int k = 0; k < 3; ++k) {
    s.cells = 50 << k;
    gap[k] = solve_compressible_film(s, v0).closest_gap;
  }
  EXPECT_LT(std::abs(gap[2] - gap[1]), std::abs(gap[1] - gap[0]) / 3.0) << gap[0] << " " << gap[1] << " " << gap[2];
  EXPECT_LT(std::abs(gap[2] - gap[1]), 1e-3 * gap[2]);
}

// A softer liquid stores more of the impact in its compression: the film stops the pair farther
// out, the compressed liquid sends it back faster, and the viscous film then arrests it (no contact
// at any of these stiffnesses at St = 3). The reported density ratio is Tait's at the peak pressure.
TEST(CompressibleFilm, SofterLiquidStopsFartherAndRecoilsFaster) {
  const Case c = seed_pair();
  double last_gap = 0.0, last_recoil = std::numeric_limits<double>::infinity();
  for (double factor : {400.0, 600.0, 1200.0, 2400.0}) {
    CompressibleFilmSpec s = compressible_film_of(c, stiffness(c, factor));
    s.cavitation_pressure = -101325.0;
    s.cells = 100;  // the closest gap to 1e-4 (ConvergesInTheGrid)
    const CompressibleFilmResult r = solve_compressible_film(s, v0);
    EXPECT_EQ(r.outcome, "agglomerated") << factor;
    EXPECT_GT(r.closest_gap, 1e-6) << factor;
    if (last_gap > 0.0) {
      EXPECT_LT(r.closest_gap, last_gap) << factor;
    }
    EXPECT_LT(r.peak_recoil_speed, last_recoil) << factor;
    last_gap = r.closest_gap;
    last_recoil = r.peak_recoil_speed;
    const double tait = std::pow(1.0 + r.peak_pressure / s.stiffness, 1.0 / 7.0);
    EXPECT_NEAR(r.peak_density_ratio, tait, 1e-12 * tait) << factor;
  }
  EXPECT_GT(last_recoil, 0.0);  // even at 2400 v0 the pair parts a little before it arrests
}

// At ten times the seed's speed (St = 31) a stiff film cannot stop the pair before the contact
// gap: the run ends there and says at what speed the solids meet.
TEST(CompressibleFilm, ContactIsReportedNotModelled) {
  Case c = seed_pair();
  CompressibleFilmSpec s = compressible_film_of(c, stiffness(c, 2400));
  s.contact_gap = 2e-6;
  const CompressibleFilmResult fast = solve_compressible_film(s, 10.0 * v0);
  EXPECT_EQ(fast.outcome, "contact");
  EXPECT_GT(fast.contact_speed, 0.0);
  EXPECT_NEAR(fast.closest_gap, 2e-6, 1e-12);
}

// A liquid soft enough (C0 = 10 and 30 v0, the density up to 6 times rho0 at the peak) at
// St = 3.7 gives back enough of the impact that the pair leaves the film: the rebound outcome, its
// e read at h0 below the largest recoil speed (the film still drags on the way out), the softer
// liquid faster; e converged in the grid to 1e-3. Started at rest (p = 0) instead of in the
// incompressible film of v0, the liquid is first compressed before it flows out, storing rather
// than dissipating: e is higher (0.233 against 0.184: with a liquid this soft the start matters).
// At 100 v0 the film arrests the pair.
TEST(CompressibleFilm, VerySoftLiquidSendsThePairBack) {
  const Case c = seed_pair();
  const double speed = 0.25;
  auto film = [&](double factor, int cells, bool lubrication_start) {
    CompressibleFilmSpec s = compressible_film_of(c, c.liquid.density * std::pow(factor * speed, 2) / 7.0);
    s.cavitation_pressure = -101325.0;
    s.cells = cells;
    s.lubrication_start = lubrication_start;
    return solve_compressible_film(s, speed);
  };
  const CompressibleFilmResult softest = film(10.0, 200, true), soft = film(30.0, 200, true);
  for (const CompressibleFilmResult* r : {&softest, &soft}) {
    EXPECT_EQ(r->outcome, "rebound");
    EXPECT_GT(r->e, 0.0);
    EXPECT_LE(r->e, r->peak_recoil_speed / speed);
    EXPECT_GT(r->closest_gap, 1e-6);
  }
  EXPECT_GT(softest.e, soft.e);
  EXPECT_NEAR(film(10.0, 100, true).e, softest.e, 1e-3);
  const CompressibleFilmResult at_rest = film(10.0, 200, false);
  EXPECT_EQ(at_rest.outcome, "rebound");
  EXPECT_GT(at_rest.e, softest.e + 0.02) << at_rest.e << " " << softest.e;
  EXPECT_EQ(film(100.0, 200, true).outcome, "agglomerated");
}

TEST(CompressibleFilm, BadInputNamesTheField) {
  const Case c = seed_pair();
  const CompressibleFilmSpec good = compressible_film_of(c, stiffness(c, 600));
  auto refused = [&](CompressibleFilmSpec s, const std::string& needle, double speed = v0) {
    try {
      (void)solve_compressible_film(s, speed);
      ADD_FAILURE() << needle << " accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  struct Bad {
    void (*spoil)(CompressibleFilmSpec&);
    const char* needle;
  };
  for (const Bad& b :
       {Bad{[](CompressibleFilmSpec& s) { s.stiffness = 0.0; }, "stiffness = 0"},
        Bad{[](CompressibleFilmSpec& s) { s.cells = 5; }, "cells = 5"},
        Bad{[](CompressibleFilmSpec& s) { s.contact_gap = 1e-3; }, "contact_gap = 0.001"},
        Bad{[](CompressibleFilmSpec& s) { s.domain_radius = 0.02; }, "domain_radius = 0.02"},
        Bad{[](CompressibleFilmSpec& s) { s.cavitation_pressure = 1e5; }, "cavitation_pressure = 100000"},
        Bad{[](CompressibleFilmSpec& s) { s.cells = 5000; }, "cells = 5000"}}) {
    CompressibleFilmSpec s = good;
    b.spoil(s);
    refused(s, b.needle);
  }
  refused(good, "v0 = -1", -1.0);
  Case no_domain = c;
  no_domain.model.domain_radius.reset();
  EXPECT_THROW((void)compressible_film_of(no_domain, 1e7), InputError);
}
