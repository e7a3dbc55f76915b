#pragma once
/// Discrete SPH operators on a particle set (rung 0 of the verification ladder).
///  - Kernel gradient correction (Bonet & Lok 1999, Comput. Methods Appl. Mech. Eng. 180, 97):
///    L_a = (sum_b V_b (x_b - x_a) (grad_a W_ab)^T)^{-1}, corrected grad~W_ab = L_a grad_a W_ab,
///    so that sum_b V_b (f_b - f_a) grad~W_ab is exact for every linear f, also where the
///    kernel support is not full (near walls and free surfaces).
///  - Laplacian after Morris, Fox & Zhu (1997, J. Comput. Phys. 136, 214), the viscous term of
///    the seed's Eq. 16: lap f_a = 2 sum_b V_b (f_a - f_b) x_ab . grad_a W_ab / (|x_ab|^2 + 0.01 h^2).
///  - r-z axisymmetric divergence: the planar operator in (r, z) plus the hoop term u_r / r.
/// The same templates serve planar and r-z (D = 2) and 3D (D = 3).
#include <cmath>
#include <vector>

#include <Eigen/Dense>

#include "sph/kernel.hpp"
#include "sph/neighbours.hpp"

namespace pendular::sph {

template <int D>
struct ParticleSet {
  std::vector<Vec<D>> x;  ///< positions [m] (r-z: (r, z))
  std::vector<double> V;  ///< volumes m/rho [m^D, or m^2 per radian-free area in r-z]
};

/// grad_a W_ab for the pair, x_ab = x_a - x_b.
template <int D>
Vec<D> kernel_gradient(const WendlandC2<D>& W, const Vec<D>& x_ab) {
  const double r = x_ab.norm();
  if (r <= 0.0) return Vec<D>::Zero();
  return W.derivative(r) / r * x_ab;
}

/// The correction matrices L_a of every particle (identity where the moment matrix is singular).
template <int D>
std::vector<Eigen::Matrix<double, D, D>> gradient_correction(const ParticleSet<D>& p, const WendlandC2<D>& W,
                                                             const CellList<D>& cells) {
  std::vector<Eigen::Matrix<double, D, D>> L(p.x.size());
  for (std::size_t a = 0; a < p.x.size(); ++a) {
    Eigen::Matrix<double, D, D> M = Eigen::Matrix<double, D, D>::Zero();
    cells.for_each_neighbour(a, [&](std::size_t b) {
      M += p.V[b] * (p.x[b] - p.x[a]) * kernel_gradient(W, Vec<D>(p.x[a] - p.x[b])).transpose();
    });
    // singular moment matrix (an isolated particle, or a line of them): no correction
    const double scale = std::pow(M.norm(), D);
    L[a] = std::abs(M.determinant()) > 1e-10 * scale ? Eigen::Matrix<double, D, D>(M.inverse())
                                                     : Eigen::Matrix<double, D, D>::Identity();
  }
  return L;
}

/// Corrected gradient of a scalar field at every particle.
template <int D>
std::vector<Vec<D>> corrected_gradient(const ParticleSet<D>& p, const std::vector<double>& f, const WendlandC2<D>& W,
                                       const CellList<D>& cells, const std::vector<Eigen::Matrix<double, D, D>>& L) {
  std::vector<Vec<D>> g(p.x.size(), Vec<D>::Zero());
  for (std::size_t a = 0; a < p.x.size(); ++a) {
    cells.for_each_neighbour(a, [&](std::size_t b) {
      g[a] += p.V[b] * (f[b] - f[a]) * (L[a] * kernel_gradient(W, Vec<D>(p.x[a] - p.x[b])));
    });
  }
  return g;
}

/// Morris Laplacian of a scalar field at every particle.
template <int D>
std::vector<double> morris_laplacian(const ParticleSet<D>& p, const std::vector<double>& f, const WendlandC2<D>& W,
                                     const CellList<D>& cells) {
  std::vector<double> lap(p.x.size(), 0.0);
  const double eta2 = 0.01 * W.h * W.h;
  for (std::size_t a = 0; a < p.x.size(); ++a) {
    cells.for_each_neighbour(a, [&](std::size_t b) {
      const Vec<D> x_ab = p.x[a] - p.x[b];
      lap[a] += 2.0 * p.V[b] * (f[a] - f[b]) * x_ab.dot(kernel_gradient(W, x_ab)) / (x_ab.squaredNorm() + eta2);
    });
  }
  return lap;
}

/// r-z divergence of a velocity (u_r, u_z): d u_r/dr + d u_z/dz (corrected gradients) + u_r / r.
inline std::vector<double> axisymmetric_divergence(const ParticleSet<2>& p, const std::vector<double>& u_r,
                                                   const std::vector<double>& u_z, const WendlandC2<2>& W,
                                                   const CellList<2>& cells, const std::vector<Eigen::Matrix2d>& L) {
  const auto g_r = corrected_gradient(p, u_r, W, cells, L);
  const auto g_z = corrected_gradient(p, u_z, W, cells, L);
  std::vector<double> div(p.x.size());
  for (std::size_t a = 0; a < p.x.size(); ++a) div[a] = g_r[a][0] + g_z[a][1] + u_r[a] / p.x[a][0];
  return div;
}

}  // namespace pendular::sph
