// SPH rung 0: kernel normalisation, the neighbour search, and the operators — the
// corrected gradient of a linear field exact to round-off in the interior and at the edges, the
// Morris Laplacian of a quadratic to the percent level, and the r-z divergence of (r, -2z).
#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>
#include <set>

#include <gtest/gtest.h>

#include "sph/operators.hpp"

using namespace pendular::sph;

namespace {

ParticleSet<2> lattice2(int n, double dx) {
  ParticleSet<2> p;
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      p.x.push_back(Vec<2>((i + 0.5) * dx, (j + 0.5) * dx));
      p.V.push_back(dx * dx);
    }
  }
  return p;
}

}  // namespace

TEST(SphKernel, WendlandIntegratesToOne) {
  const WendlandC2<2> W2{1.0};
  double sum2 = 0.0;
  const double d = 0.01;
  for (double x = -2.0 + d / 2; x < 2.0; x += d) {
    for (double y = -2.0 + d / 2; y < 2.0; y += d) sum2 += W2.value(std::hypot(x, y)) * d * d;
  }
  EXPECT_NEAR(sum2, 1.0, 1e-4);  // midpoint rule at h/100
  const WendlandC2<3> W3{1.0};
  double sum3 = 0.0;
  const double e = 0.04;
  for (double x = -2.0 + e / 2; x < 2.0; x += e) {
    for (double y = -2.0 + e / 2; y < 2.0; y += e) {
      for (double z = -2.0 + e / 2; z < 2.0; z += e) sum3 += W3.value(std::sqrt(x * x + y * y + z * z)) * e * e * e;
    }
  }
  EXPECT_NEAR(sum3, 1.0, 1e-3);  // midpoint rule at h/25
  // dW/dr against a central difference
  for (double r : {0.1, 0.7, 1.3, 1.9}) {
    EXPECT_NEAR(W2.derivative(r), (W2.value(r + 1e-6) - W2.value(r - 1e-6)) / 2e-6, 1e-7);
  }
}

TEST(SphNeighbours, CellListFindsExactlyThePairsWithinTheRadius) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0.0, 10.0);
  std::vector<Vec<3>> x(400);
  for (auto& p : x) p = Vec<3>(u(rng), u(rng), u(rng));
  const double radius = 1.7;
  const CellList<3> cells(x, radius);
  for (std::size_t a = 0; a < x.size(); a += 7) {
    std::set<std::size_t> found, brute;
    cells.for_each_neighbour(a, [&](std::size_t b) { found.insert(b); });
    for (std::size_t b = 0; b < x.size(); ++b) {
      if (b != a && (x[b] - x[a]).norm() < radius) brute.insert(b);
    }
    EXPECT_EQ(found, brute) << a;
  }
}

TEST(SphOperators, CorrectedGradientOfALinearFieldIsExactEverywhere2D) {
  const double dx = 1e-5;
  const ParticleSet<2> p = lattice2(24, dx);
  const WendlandC2<2> W{1.3 * dx};
  const CellList<2> cells(p.x, W.support());
  const auto L = gradient_correction(p, W, cells);
  std::vector<double> f;
  for (const auto& x : p.x) f.push_back(3.0 * x[0] / dx - 2.0 * x[1] / dx + 1.0);
  const auto g = corrected_gradient(p, f, W, cells, L);
  for (std::size_t a = 0; a < p.x.size(); ++a) {  // corners and edges included
    EXPECT_NEAR(g[a][0] * dx, 3.0, 1e-10);        // round-off of sums of ~30 terms of order 1
    EXPECT_NEAR(g[a][1] * dx, -2.0, 1e-10);
  }
}

TEST(SphOperators, CorrectedGradientOfALinearFieldIsExact3D) {
  ParticleSet<3> p;
  const int n = 10;
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      for (int k = 0; k < n; ++k) {
        p.x.push_back(Vec<3>(i + 0.5, j + 0.5, k + 0.5));
        p.V.push_back(1.0);
      }
    }
  }
  const WendlandC2<3> W{1.2};
  const CellList<3> cells(p.x, W.support());
  const auto L = gradient_correction(p, W, cells);
  std::vector<double> f;
  for (const auto& x : p.x) f.push_back(x[0] - 4.0 * x[1] + 0.5 * x[2]);
  const auto g = corrected_gradient(p, f, W, cells, L);
  for (const auto& ga : g) EXPECT_NEAR((ga - Vec<3>(1.0, -4.0, 0.5)).norm(), 0.0, 1e-10);  // round-off
}

TEST(SphOperators, MorrisLaplacianOfAQuadraticInTheInterior) {
  // the lattice error of the Morris form falls as h/dx grows (wider support, smoother sums)
  double previous = 1.0;
  for (double ratio : {1.3, 1.6, 2.0}) {
    const double dx = 1.0;
    const ParticleSet<2> p = lattice2(30, dx);
    const WendlandC2<2> W{ratio * dx};
    const CellList<2> cells(p.x, W.support());
    std::vector<double> f;
    for (const auto& x : p.x) f.push_back(x[0] * x[0] + x[1] * x[1]);  // lap f = 4
    const auto lap = morris_laplacian(p, f, W, cells);
    double worst = 0.0;
    for (std::size_t a = 0; a < p.x.size(); ++a) {
      const auto& x = p.x[a];
      if (x[0] < 5 || x[0] > 25 || x[1] < 5 || x[1] > 25) continue;  // full kernel support only
      worst = std::max(worst, std::abs(lap[a] / 4.0 - 1.0));
    }
    std::printf("Morris Laplacian, h/dx = %.1f: largest relative error %.4f\n", ratio, worst);
    // the percent level expected of the lattice sum of a Wendland kernel plus the 0.01 h^2
    // regularisation of Eq. 16 (3.7 % at 1.3, measured), falling with h/dx
    EXPECT_LT(worst, 0.05);
    EXPECT_LT(worst, previous);
    previous = worst;
  }
}

TEST(SphOperators, AxisymmetricDivergenceOfAnIncompressibleField) {
  // r-z particles weighted by their meridian area dr dz, as the solver weights them;
  // u = (r, -2z): div u = 1 + 1 (hoop u_r/r) - 2 = 0; u = (r, 0): div u = 2, the hoop term half
  ParticleSet<2> p;
  const double dr = 1e-5;
  for (int i = 0; i < 20; ++i) {
    for (int j = 0; j < 20; ++j) {
      const double r = (i + 0.5) * dr;
      p.x.push_back(Vec<2>(r, (j + 0.5) * dr));
      p.V.push_back(dr * dr);
    }
  }
  const WendlandC2<2> W{1.3 * dr};
  const CellList<2> cells(p.x, W.support());
  const auto L = gradient_correction(p, W, cells);
  std::vector<double> u_r, u_z;
  for (const auto& x : p.x) {
    u_r.push_back(x[0]);
    u_z.push_back(-2.0 * x[1]);
  }
  const auto div = axisymmetric_divergence(p, u_r, u_z, W, cells, L);
  for (double d : div) EXPECT_NEAR(d, 0.0, 1e-9);  // round-off relative to the terms of order 1
  const std::vector<double> zero(p.x.size(), 0.0);
  const auto radial = axisymmetric_divergence(p, u_r, zero, W, cells, L);
  for (double d : radial) EXPECT_NEAR(d, 2.0, 1e-9);  // without the hoop term this would be 1
}
