// The SPH collision stage's parts that have closed forms: the Reynolds film it starts from, and
// the extrapolation of e to a vanishing spacing.
#include <cmath>
#include <numbers>
#include <vector>

#include <gtest/gtest.h>

#include "sph/setups.hpp"
#include "sph/study.hpp"

namespace {

using namespace pendular::sph;

SphereGapSpec film_spec(bool sphere_sphere) {
  SphereGapSpec s{};
  s.fluid = {970.0, 3.0, 100.0};
  s.numerics.spacing = 5e-6;
  s.radius = 12.7e-3;
  s.gap = 84e-6;
  s.domain_radius = 2e-3;
  s.speed = 0.1;
  s.sphere_sphere = sphere_sphere;
  return s;
}

// Volume balance: the film's flux through the cylinder of radius r is the volume the sphere
// sweeps inside it, pi r^2 V; the velocity is -V on the sphere and 0 (no slip) or free slip on
// the plane.
TEST(SphLubricationStart, FluxAndBoundaryValues) {
  for (bool mid_plane : {false, true}) {
    const SphereGapSpec spec = film_spec(mid_plane);
    const LubricationField film(spec);
    for (double r : {1e-4, 5e-4, 1.5e-3}) {
      const double h = film.gap(r);
      constexpr int n = 2000;  // midpoint rule: exact to ~1e-7 for the cubic profile
      double flux = 0.0;
      for (int k = 0; k < n; ++k) flux += film.at(r, (k + 0.5) * h / n).velocity[0] * h / n;
      EXPECT_NEAR(2.0 * std::numbers::pi * r * flux, std::numbers::pi * r * r * spec.speed,
                  1e-6 * std::numbers::pi * r * r * spec.speed)
          << "mid-plane " << mid_plane << " r " << r;
      EXPECT_NEAR(film.at(r, h).velocity[1], -spec.speed, 1e-12);  // moves with the sphere
      EXPECT_NEAR(film.at(r, h).velocity[0], 0.0, 1e-12);          // no slip on the sphere
      EXPECT_NEAR(film.at(r, 0.0).velocity[1], 0.0, 1e-12);        // the plane does not move
    }
  }
}

// The film's pressure integrates to the truncated Reynolds force 6 pi mu r*^2 V / H (1 - H/H_c)^2
// of the relative speed (two spheres: r* = R/2, H = 2h, relative speed 2V; sphere on a plane:
// r* = R, H = h), to the parabolic gap's O((R_d / R)^2) and the quadrature's error.
TEST(SphLubricationStart, PressureIntegratesToTheTruncatedLaw) {
  for (bool mid_plane : {false, true}) {
    const SphereGapSpec spec = film_spec(mid_plane);
    const LubricationField film(spec);
    constexpr int n = 4000;
    double force = 0.0;
    const double dr = spec.domain_radius / n;
    for (int k = 0; k < n; ++k) {
      const double r = (k + 0.5) * dr;
      force += film.at(r, 0.0).pressure * 2.0 * std::numbers::pi * r * dr;
    }
    const double r_star = mid_plane ? 0.5 * spec.radius : spec.radius;
    const double H = (mid_plane ? 2.0 : 1.0) * spec.gap, v = (mid_plane ? 2.0 : 1.0) * spec.speed;
    const double Hc = H + spec.domain_radius * spec.domain_radius / (2.0 * r_star);
    const double law =
        6.0 * std::numbers::pi * spec.fluid.viscosity * r_star * r_star * v / H * std::pow(1.0 - H / Hc, 2);
    EXPECT_NEAR(force / law, 1.0, 0.01) << "mid-plane " << mid_plane;  // the sphere's h(r) against the parabola
  }
}

// Data exactly first order in dx extrapolate to their intercept with no spread; a second-order
// series gives the linear fit an error that the spread of the fits must cover.
TEST(SphStudy, ExtrapolationOfExactSeries) {
  const std::vector<double> dx = {20e-6, 15e-6, 10e-6, 7.5e-6, 5e-6};
  std::vector<double> linear, quadratic;
  for (double d : dx) {
    linear.push_back(0.40 - 3000.0 * d);
    quadratic.push_back(0.40 - 2e8 * d * d);
  }
  const Extrapolation a = extrapolate(dx, linear);
  EXPECT_NEAR(a.e0, 0.40, 1e-12);
  EXPECT_LT(a.sigma, 1e-10);
  EXPECT_EQ(a.fits.size(), 5u);
  const Extrapolation b = extrapolate(dx, quadratic);
  EXPECT_GT(std::abs(b.fits.front().e0 - 0.40), 0.02);  // the first-order fit is wrong on these data,
  EXPECT_FALSE(b.fits.front().defensible);              // its residual says so,
  EXPECT_NEAR(b.e0, 0.40, 1e-9);                        // the second-order fit takes over
  EXPECT_GT(b.sigma, 0.005);  // and the asymptotic fits on the finest points widen the uncertainty
  // a first-order series with noise below the reproducibility floor keeps the first-order fit
  std::vector<double> noisy = linear;
  noisy[2] += 0.001;
  const Extrapolation c = extrapolate(dx, noisy);
  EXPECT_EQ(c.headline, "linear, all points");
  EXPECT_NEAR(c.e0, 0.40, 0.002);
  EXPECT_LT(std::abs(c.e0 - 0.40), c.sigma);
  EXPECT_THROW(extrapolate({1e-5}, {0.3}), std::invalid_argument);
  EXPECT_THROW(extrapolate({1e-5, 1e-5}, {0.3, 0.4}), std::invalid_argument);
}

// e exactly linear in k is carried to k = 1 with its slope and the measured floor as uncertainty;
// a curved e(k) gives the linear fit an error that the distance to the quadratic must cover; two
// runs fit a line exactly; the runs' order does not matter.
TEST(SphStudy, DensityScaleFitToTheRealLiquid) {
  const std::vector<double> k = {30.0, 10.0, 20.0};
  std::vector<double> linear, curved;
  for (double s : k) {
    linear.push_back(0.128 + 4.5e-4 * (s - 1.0));
    curved.push_back(0.128 + 4.5e-4 * (s - 1.0) + 1e-5 * (s - 1.0) * (s - 1.0));
  }
  const DensityScaleFit a = fit_density_scale(k, linear);
  EXPECT_NEAR(a.e_at_real_density, 0.128, 1e-12);
  EXPECT_NEAR(a.slope, 4.5e-4, 1e-12);
  EXPECT_EQ(a.sigma, density_scale_fit_floor);
  EXPECT_EQ(a.density_scales, (std::vector<double>{10.0, 20.0, 30.0}));
  EXPECT_NEAR(a.e.front(), linear[1], 0.0);
  const DensityScaleFit b = fit_density_scale(k, curved);
  // the line through k - 1 = 9, 19, 29 misses the curvature by 1e-5 times the intercept of the
  // least-squares line of x^2, 1283/3 - 38 * 19 = -294.33
  const double miss = 1e-5 * (1283.0 / 3.0 - 38.0 * 19.0);
  EXPECT_NEAR(b.e_at_real_density, 0.128 + miss, 1e-10);
  EXPECT_NEAR(b.quadratic_e_at_real_density, 0.128, 1e-10);
  EXPECT_NEAR(b.sigma, -miss, 1e-10);  // above the floor: the quadratic's distance says by how much
  const DensityScaleFit two = fit_density_scale({10.0, 20.0}, {linear[1], linear[2]});
  EXPECT_NEAR(two.e_at_real_density, 0.128, 1e-12);
  EXPECT_EQ(two.sigma, density_scale_fit_floor);
  EXPECT_TRUE(std::isnan(two.quadratic_e_at_real_density));
  EXPECT_THROW(fit_density_scale({10.0}, {0.13}), std::invalid_argument);
  EXPECT_THROW(fit_density_scale({10.0, 10.0}, {0.13, 0.14}), std::invalid_argument);
}

// The compressible film has no inertia: runs at one C0 and several k at the film's stiffness
// share one film (their stiffnesses equal to rounding), listed once with their k; another C0 or
// a stiffer film (C0 kept) is a film of its own.
TEST(SphStudy, FilmLimitsOncePerFilm) {
  std::vector<StudyRow> rows;
  nlohmann::json by_run;
  auto add = [&](double c0, double k, double stiffness) {
    StudyRow row;
    row.c0_factor = c0;
    row.density_scale = k;
    row.folder = "runs/run_" + std::to_string(rows.size());
    rows.push_back(row);
    by_run["run_" + std::to_string(rows.size() - 1)]["compressible_film"] = {{"stiffness", stiffness}};
  };
  add(600.0, 20.0, 2.1e6);
  add(600.0, 10.0, 2.1e6 * (1.0 + 1e-14));
  add(600.0, 10.0, 2.1e6);  // another spacing of the same series
  add(600.0, 30.0, 2.1e7);
  add(1200.0, 10.0, 2.1e6);
  // a film that failed has no stiffness: once per (C0, k), however many spacings
  for (int spacing = 0; spacing < 2; ++spacing) {
    add(300.0, 10.0, 0.0);
    by_run["run_" + std::to_string(rows.size() - 1)]["compressible_film"] = {{"error", "CVode failed"}};
  }
  add(300.0, 20.0, 0.0);
  by_run["run_" + std::to_string(rows.size() - 1)]["compressible_film"] = {{"error", "CVode failed"}};
  const std::vector<FilmLimit> limits = film_limits(rows, by_run);
  ASSERT_EQ(limits.size(), 5u);
  EXPECT_EQ(limits[3].density_scales, (std::vector<double>{10.0}));
  EXPECT_EQ(limits[4].density_scales, (std::vector<double>{20.0}));
  EXPECT_EQ(limits[0].density_scales, (std::vector<double>{10.0, 20.0}));
  EXPECT_EQ(limits[0].density_scale_list(), "10, 20");
  EXPECT_EQ(limits[1].density_scales, (std::vector<double>{30.0}));
  EXPECT_EQ(limits[2].c0_factor, 1200.0);
}

}  // namespace

namespace {

// The ringed sphere's geometry: its lowest point is the axis cap's tip, r_m below the smooth
// sphere; between rings the sphere itself; and the lattice of the set-up puts no fluid inside it
// and boundary particles only inside it.
TEST(SphRings, GeometryAndLattice) {
  SphereGapSpec spec = film_spec(true);
  spec.gap = 110e-6;
  spec.ring_radius = 32.5e-6;
  spec.ring_pitch = 97.5e-6;
  spec.numerics.spacing = 8e-6;
  const RingedSphere body(spec);
  EXPECT_NEAR(body.surface_height(0.0, 0.0), spec.gap - spec.ring_radius, 1e-12);
  const double between = 0.5 * spec.ring_pitch;  // halfway to the next ring: the smooth sphere
  EXPECT_NEAR(body.surface_height(between, 0.0),
              spec.gap + spec.radius - std::sqrt(spec.radius * spec.radius - between * between), 1e-12);
  EXPECT_NEAR(body.surface_height(0.0, -5e-6), spec.gap - spec.ring_radius - 5e-6, 1e-12);  // moves with it
  EXPECT_NEAR(body.signed_distance(Vec<2>(0.0, spec.gap - spec.ring_radius - 1e-6), 0.0), 1e-6, 1e-12);
  const System<2> s = sphere_gap(spec);
  std::size_t fluid = 0, walls = 0;
  for (std::size_t i = 0; i < s.x.size(); ++i) {
    const double d = body.signed_distance(s.x[i], 0.0);
    if (s.body[i] < 0) {
      ++fluid;
      EXPECT_GT(d, 0.0) << "fluid inside the body at " << s.x[i].transpose();
    } else {
      ++walls;
      EXPECT_LT(d, 0.0) << "wall outside the body at " << s.x[i].transpose();
      EXPECT_NEAR(s.depth[i], -d, 1e-12);
    }
  }
  EXPECT_GT(fluid, 1000u);
  EXPECT_GT(walls, 500u);
}

}  // namespace
