#include "validation/gp_correction.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace pendular::validation {
namespace {

using Eigen::Index;
using Eigen::MatrixXd;
using Eigen::VectorXd;

/// Standardised covariates, constant columns dropped.
MatrixXd covariates(const DataSet& data) {
  const auto n = static_cast<Index>(data.points.size());
  MatrixXd Z(n, 9);
  for (Index i = 0; i < n; ++i) {
    const Measurement& m = data.points[static_cast<std::size_t>(i)];
    const Case& c = m.collision;
    Z.row(i) << std::log(stokes_number(c, m.v0)), std::log(m.v0), std::log(c.liquid.viscosity),
        std::log(c.liquid.film_thickness), std::log(std::max(c.model.roughness, 1e-12)), c.restitution_dry,
        std::log(c.striker.radius), std::log(c.striker.youngs_modulus), std::log(c.striker.density);
  }
  std::vector<Index> keep;
  for (Index j = 0; j < Z.cols(); ++j) {
    const double mean = Z.col(j).mean();
    const double sd = std::sqrt((Z.col(j).array() - mean).square().mean());
    if (sd > 1e-9 * (1.0 + std::abs(mean))) {
      Z.col(j) = (Z.col(j).array() - mean) / sd;
      keep.push_back(j);
    }
  }
  MatrixXd out(n, static_cast<Index>(keep.size()));
  for (std::size_t k = 0; k < keep.size(); ++k) out.col(static_cast<Index>(k)) = Z.col(keep[k]);
  return out;
}

MatrixXd kernel(const MatrixXd& Z, const std::vector<std::size_t>& a, const std::vector<std::size_t>& b, double amp2,
                double length) {
  MatrixXd K(static_cast<Index>(a.size()), static_cast<Index>(b.size()));
  for (std::size_t i = 0; i < a.size(); ++i) {
    for (std::size_t j = 0; j < b.size(); ++j) {
      const double d2 = (Z.row(static_cast<Index>(a[i])) - Z.row(static_cast<Index>(b[j]))).squaredNorm();
      K(static_cast<Index>(i), static_cast<Index>(j)) = amp2 * std::exp(-0.5 * d2 / (length * length));
    }
  }
  return K;
}

}  // namespace

double gp_corrected_gap(const DataSet& data, const std::vector<double>& residual, const std::vector<GpFold>& folds) {
  const MatrixXd Z = covariates(data);
  const std::size_t n = data.points.size();
  std::vector<std::size_t> all(n);
  for (std::size_t i = 0; i < n; ++i) all[i] = i;
  const VectorXd r = Eigen::Map<const VectorXd>(residual.data(), static_cast<Index>(n));
  const double scale = std::sqrt(std::max<double>(1.0, static_cast<double>(Z.cols())));
  // hyperparameters by the log marginal likelihood, -r^T C^-1 r / 2 - ln det C / 2
  double best_ll = -std::numeric_limits<double>::infinity(), amp2 = 0.0, length = 1.0;
  for (const double a2 : {0.0, 0.25, 0.5, 1.0, 2.0, 4.0, 8.0, 16.0, 32.0}) {
    for (const double l : {0.25, 0.5, 1.0, 2.0, 4.0}) {
      const MatrixXd C =
          kernel(Z, all, all, a2, l * scale) + MatrixXd::Identity(static_cast<Index>(n), static_cast<Index>(n));
      const Eigen::LLT<MatrixXd> llt(C);
      const double logdet = 2.0 * llt.matrixL().toDenseMatrix().diagonal().array().log().sum();
      const double ll = -0.5 * r.dot(llt.solve(r)) - 0.5 * logdet;
      if (ll > best_ll) {
        best_ll = ll;
        amp2 = a2;
        length = l * scale;
      }
      if (a2 == 0.0) break;  // the length does not matter without amplitude
    }
  }
  double total = 0.0;
  std::size_t counted = 0;
  for (const GpFold& f : folds) {
    const VectorXd rt =
        Eigen::Map<const VectorXd>(f.train_residual.data(), static_cast<Index>(f.train_residual.size()));
    const MatrixXd Ktt = kernel(Z, f.train_points, f.train_points, amp2, length) +
                         MatrixXd::Identity(static_cast<Index>(rt.size()), static_cast<Index>(rt.size()));
    const MatrixXd Kht = kernel(Z, f.held.points, f.train_points, amp2, length);
    const MatrixXd Khh = kernel(Z, f.held.points, f.held.points, amp2, length);
    const Eigen::LLT<MatrixXd> llt(Ktt);
    const VectorXd mean = Kht * llt.solve(rt);
    const MatrixXd post = Khh - Kht * llt.solve(Kht.transpose());
    // the points the held-out gap counts: not the sticks the baseline also sticks at (a zero
    // residual whatever the noise), which the process's mean would move off zero
    std::vector<Index> keep;
    for (std::size_t a = 0; a < f.held.points.size(); ++a) {
      if (!(data.points[f.held.points[a]].e == 0.0 && f.held.residual(static_cast<Index>(a)) == 0.0)) {
        keep.push_back(static_cast<Index>(a));
      }
    }
    counted += keep.size();
    if (keep.empty()) continue;
    const VectorXd d = (f.held.residual - mean)(keep);
    const MatrixXd cov = (f.held.covariance + post)(keep, keep);
    total += d.dot(cov.ldlt().solve(d));
  }
  return counted > 0 ? total / static_cast<double>(counted) : 0.0;
}

}  // namespace pendular::validation
