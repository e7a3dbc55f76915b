#include "sph/density_scale_fit.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>

#include "sph/power_fit.hpp"

namespace pendular::sph {

DensityScaleFit fit_density_scale(const std::vector<double>& density_scales, const std::vector<double>& e) {
  if (density_scales.size() != e.size() || density_scales.size() < 2) {
    throw std::invalid_argument("fit_density_scale: two or more runs, as many k as values of e");
  }
  std::map<double, double> by_k;  // ascending in k
  for (std::size_t i = 0; i < e.size(); ++i) {
    if (!by_k.emplace(density_scales[i], e[i]).second) {
      throw std::invalid_argument("fit_density_scale: the density scales must differ");
    }
  }
  DensityScaleFit fit;
  std::vector<double> above_one;  // k - 1
  for (const auto& [k, value] : by_k) {
    fit.density_scales.push_back(k);
    fit.e.push_back(value);
    above_one.push_back(k - 1.0);
  }
  const PowerFit line = fit_powers(above_one, fit.e, {0.0, 1.0});
  fit.e_at_real_density = line.coefficients[0];
  fit.slope = line.coefficients[1];
  fit.rms_residual = line.rms_residual;
  fit.sigma = std::max(line.standard_error, density_scale_fit_floor);
  if (fit.e.size() >= 3) {
    fit.quadratic_e_at_real_density = fit_powers(above_one, fit.e, {0.0, 1.0, 2.0}).coefficients[0];
    fit.sigma = std::max(fit.sigma, std::abs(fit.quadratic_e_at_real_density - fit.e_at_real_density));
  }
  return fit;
}

}  // namespace pendular::sph
