#pragma once
/// e against the density scale k at one spacing and C0, carried to the real liquid's density.
///
/// Mass scaling multiplies the fluid's density by k at its stiffness rho0 C0^2 (the sound speed
/// C0 / sqrt k): what changes is the fluid's inertia alone, whose share of the film's force is of
/// first order in the film's Reynolds number Re = k rho v0 h0 / mu (0.11 at k = 10 for the seed's
/// pair, falling as the gap closes). At Re << 1, then, e is linear in k,
///   e(k) = e1 + s (k - 1),
/// and runs at two or more k > 1, far cheaper than the real liquid (the viscous step grows
/// k-fold), give e at k = 1 (a run at k = 1 itself, where there is one, is a point of the fit) and
/// what a chosen k costs in e, s (k - 1). Least squares over the runs; with three runs or more also
/// the quadratic e1 + s (k - 1) + q (k - 1)^2. The uncertainty is the largest of the linear e1's
/// standard error, its distance from the quadratic's e1, and 0.0025: the largest distance measured
/// between this fit and runs of the real liquid, rounded up (the seed's pair at C0 = 600 v0, fits
/// over k = 10, 20, 30 or two of them: within 3.6e-4 at 10 and 15 um; 0.9e-3 to 1.1e-3 below at
/// 28 um and 1.7e-3 to 2.1e-3 below at 20 um, where e rises less from k = 1 to 10 than from 10 to
/// 30, so that the line overstates k's effect there). With two runs the line fits exactly and its
/// linearity is assumed, not checked.
#include <limits>
#include <vector>

namespace pendular::sph {

struct DensityScaleFit {
  double spacing = 0.0, c0_factor = 0.0;  ///< the runs' [m], [-]
  std::vector<double> density_scales;     ///< k of the runs used, ascending
  std::vector<double> e;                  ///< their e
  double e_at_real_density = 0.0;         ///< e1, the linear fit at k = 1
  double slope = 0.0;                     ///< s = de/dk
  double rms_residual = 0.0;              ///< of the linear fit
  /// max(the linear e1's standard error, |quadratic e1 - linear e1| with three runs or more, 0.0025)
  double sigma = 0.0;
  double quadratic_e_at_real_density = std::numeric_limits<double>::quiet_NaN();  ///< NaN with two runs
  /// k rho v0 h0 / mu of the densest run: the fit assumes it well below one (NaN: not known)
  double reynolds_number = std::numeric_limits<double>::quiet_NaN();
};

/// The floor of sigma: how far this fit was measured from the real liquid's e.
inline constexpr double density_scale_fit_floor = 0.0025;

/// Needs two or more distinct k (std::invalid_argument otherwise); spacing and C0 are left 0.
DensityScaleFit fit_density_scale(const std::vector<double>& density_scales, const std::vector<double>& e);

}  // namespace pendular::sph
