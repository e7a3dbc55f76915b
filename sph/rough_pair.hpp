#pragma once
/// 3D: two equal rough spheres through a whole collision, the seed's rough SPH case (its section
/// III.D, Table II): hemispherical asperities (balls of radius r_m centred on the sphere's
/// surface) on a square grid of pitch p on both spheres, in one of two alignments:
///  - central: an asperity of each sphere on the axis, tip on tip; the pair is symmetric about
///    the mid-plane z = 0 as well as x = 0 and y = 0, so one eighth is computed (the mid-plane a
///    free-slip mirror, the upper sphere against its own image);
///  - interlocking: the upper sphere's grid has an asperity on the axis, the lower sphere's grid
///    is shifted by (p/2, p/2), so the upper tip meets the trough between four lower asperities
///    (and every lower tip a trough of the upper grid); symmetric about x = 0 and y = 0 only, so
///    a quarter holding both spheres is computed.
/// At pitch 3 r_m the asperities of the two grids never touch in the interlocking alignment
/// (their axes are p / sqrt 2 = 2.12 r_m apart): the first solid contact is an asperity tip on
/// the other sphere's surface, at a surface gap of r_m; in the central one it is tip on tip, at
/// 2 r_m.
#include <optional>
#include <vector>

#include "sph/system.hpp"
#include "sph/vec.hpp"

namespace pendular::sph {

enum class Alignment { central, interlocking };

/// A sphere of radius R whose surface faces the mid-plane z = 0 from above (side +1) or below
/// (side -1), `gap` from it on the axis, with hemispherical asperities of radius `asperity`
/// centred on its surface over the grid (offset + i p, offset + j p) in (x, y); moved by dz along z.
class AsperitySphere {
 public:
  AsperitySphere(double radius, double gap, int side, double asperity, double pitch, double offset);
  /// Signed distance of x from the surface of the sphere and its asperities (their union):
  /// > 0 in the liquid, < 0 inside (there: minus the deeper of the two depths, a lower bound of
  /// the union's).
  [[nodiscard]] double signed_distance(const Vec<3>& x, double dz) const;
  /// The unit normal into the liquid of the surface nearer to x (at an asperity's centre, where
  /// every direction is as near, the sphere's).
  [[nodiscard]] Vec<3> normal(const Vec<3>& x, double dz) const;
  [[nodiscard]] double asperity_radius() const noexcept { return asperity_; }
  [[nodiscard]] double radius() const noexcept { return radius_; }
  [[nodiscard]] Vec<3> centre(double dz) const;
  /// The point of the sphere's own surface over (x, y), on the side facing the mid-plane.
  [[nodiscard]] Vec<3> surface_point(double x, double y, double dz) const;
  /// The asperities' centres at rest whose grid node lies in [-r_a, reach]^2 in (x, y) (those
  /// that reach into the quadrant x, y > 0 out to `reach`).
  [[nodiscard]] std::vector<Vec<3>> asperity_centres(double reach) const;

 private:
  /// The centre of the asperity whose grid node is nearest to x in (x, y).
  [[nodiscard]] Vec<3> nearest_asperity(const Vec<3>& x, double dz) const;
  double radius_, gap_, asperity_, pitch_, offset_;
  int side_;
};

/// The pair: both spheres of radius R with their surfaces `gap` above and below the mid-plane on
/// the axis (the surface gap 2 gap), liquid between them out to `domain_radius` (the outflow past
/// it removed at R_d + 3h, held at p = 0 beyond R_d), at rest; the upper sphere (body 0) moves
/// down at speed / 2 and the lower (interlocking: body 1; central: the mirror image) up at
/// speed / 2, both free with `mass` each (the quarter's: a quarter of a sphere's). The fluid on
/// a cubic lattice of spacing dx, the points at least 0.4 dx from both walls; the boundary
/// particles in layers along the surfaces, as the r-z rings' (a lattice wall's first layer lies
/// anywhere from 0 to dx deep, and the fluid passed through asperities of a spacing or two):
/// concentric shells inside each asperity (radii r_m - (k + 1/2) dx, about one point per dx^2)
/// and, under each lattice column, points at depths (k + 1/2) dx along the sphere's radius; kept
/// where they lie 0.25 dx to the kernel support deep in the union and at least 0.6 dx from a
/// point already kept (the asperities' shells first).
struct RoughPairSpec {
  FluidProperties fluid;
  Numerics numerics;
  double radius;
  double gap;  ///< each sphere's surface to the mid-plane on the axis [m]
  double domain_radius;
  double speed;  ///< relative approach speed v0 [m/s]
  double asperity_radius;
  double asperity_pitch;
  Alignment alignment = Alignment::central;
  double mass = 0.0;  ///< per sphere, the computed part's (> 0)
};

/// The upper sphere of the pair (body 0) and the lower one (the mirror image in the central
/// alignment, body 1 in the interlocking one) as AsperitySpheres at rest.
AsperitySphere upper_sphere(const RoughPairSpec& spec);
AsperitySphere lower_sphere(const RoughPairSpec& spec);

System<3> rough_sphere_pair_3d(const RoughPairSpec& spec);

}  // namespace pendular::sph
