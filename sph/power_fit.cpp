#include "sph/power_fit.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <Eigen/Dense>

namespace pendular::sph {

double PowerFit::value_at(double x) const {
  double sum = 0.0;
  for (std::size_t j = 0; j < coefficients.size(); ++j) sum += coefficients[j] * std::pow(x, powers.at(j));
  return sum;
}

PowerFit fit_powers(const std::vector<double>& x, const std::vector<double>& y, const std::vector<double>& powers) {
  if (x.size() != y.size() || x.size() < powers.size() || powers.empty()) {
    throw std::invalid_argument("fit_powers: as many x as y, and at least as many points as powers (one or more)");
  }
  const auto n = static_cast<Eigen::Index>(x.size()), m = static_cast<Eigen::Index>(powers.size());
  Eigen::MatrixXd A(n, m);
  Eigen::VectorXd b(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    for (Eigen::Index j = 0; j < m; ++j) A(i, j) = std::pow(x[i], powers[j]);
    b(i) = y[i];
  }
  const Eigen::VectorXd c = A.colPivHouseholderQr().solve(b);
  PowerFit fit;
  fit.coefficients.assign(c.data(), c.data() + m);
  fit.powers = powers;
  fit.rms_residual = std::sqrt((A * c - b).squaredNorm() / static_cast<double>(n));
  if (n > m) {
    const double s2 = (A * c - b).squaredNorm() / static_cast<double>(n - m);
    const Eigen::MatrixXd cov = s2 * (A.transpose() * A).inverse();
    fit.standard_error = std::sqrt(std::max(cov(0, 0), 0.0));
  }
  return fit;
}

}  // namespace pendular::sph
