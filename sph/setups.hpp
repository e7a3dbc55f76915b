#pragma once
/// The set-ups of the SPH verification ladder and of the collision film. Each fills a
/// System with fluid on a lattice of spacing dx and boundary particles in layers that cover the
/// kernel support (ceil(2h/dx) layers), the first half a spacing behind the wall surface.
#include <vector>

#include "sph/system.hpp"

namespace pendular::sph {

/// Layers of boundary particles that cover the kernel support.
int wall_layers(const Numerics& n);

/// A channel between plates y = 0 and y = width (axis 1), periodic along the others.
/// Body 0 is the lower plate (fixed), body 1 the upper (velocity `upper_velocity` along x).
/// Planar (D = 2) or 3D (D = 3).
struct ChannelSpec {
  FluidProperties fluid;
  Numerics numerics;
  int across = 20;                 ///< fluid particles across the channel
  int along = 12;                  ///< periodic length in spacings (each periodic axis)
  double upper_velocity = 0.0;     ///< Couette: the upper plate slides at this speed [m/s]
  double body_acceleration = 0.0;  ///< Poiseuille: g along x [m/s^2]
};
template <int D>
System<D> channel(const ChannelSpec& spec);

/// r-z: a pipe of radius `radius` (wall beyond it), periodic along z over `along` spacings,
/// driven by g along z (Hagen-Poiseuille). Body 0 is the pipe wall (fixed).
struct PipeSpec {
  FluidProperties fluid;
  Numerics numerics;
  int across = 20;  ///< fluid particles across the radius
  int along = 12;
  double body_acceleration = 0.0;
};
System<2> pipe(const PipeSpec& spec);

/// r-z: two coaxial disks of radius `radius`, gap `gap`, fluid between them only; the upper disk
/// (body 1) approaches at `speed`, the lower (body 0) is fixed. Fluid squeezed past the rim is
/// removed once beyond radius + 3h (Stefan's squeeze film).
struct DisksSpec {
  FluidProperties fluid;
  Numerics numerics;
  double radius;  ///< R_d [m] (planar: the half-length L of the plates)
  double gap;     ///< initial h [m]
  double speed;   ///< approach speed V [m/s]
  /// Planar: two plates of length 2L in 2D, the half x > 0 with a mirror at x = 0
  /// (F = 4 mu V L^3 / h^3 per unit depth on the half plate).
  bool planar = false;
};
System<2> disks(const DisksSpec& spec);

/// r-z: a sphere (body 0) of radius R whose lowest point is `gap` above the plane z = 0, liquid
/// filling the gap out to `domain_radius`; the plane is a no-slip wall (body 1, fixed) or the
/// mid-plane of two equal spheres (a free-slip mirror, sphere_sphere). The sphere moves down at
/// `speed`, prescribed, or starts at that speed free with `mass` (> 0). Sphere boundary
/// particles and the plane's cover r <= domain_radius; fluid past domain_radius + 3h is removed.
struct SphereGapSpec {
  FluidProperties fluid;
  Numerics numerics;
  double radius;         ///< R [m]
  double gap;            ///< initial gap from the sphere to the plane [m]
  double domain_radius;  ///< R_d [m]
  double speed;          ///< approach speed of the sphere [m/s]
  double mass = 0.0;     ///< > 0: free sphere of this mass [kg]
  bool sphere_sphere = false;
  /// The fluid starts in the Reynolds film of the sphere's speed (velocity and pressure, see
  /// lubrication_start below) instead of at rest at p = 0 under a moving sphere.
  bool lubrication_start = false;
  /// Roughness as rings (r-z): semicircular ridges of this radius centred on the sphere's surface
  /// every ring_pitch of arc from its lowest point (the first a cap on the axis), the
  /// axisymmetric proxy of hemispherical asperities on a square grid. 0: smooth.
  double ring_radius = 0.0;
  double ring_pitch = 0.0;
};
/// Smooth: the fluid in columns fitted to the gap, the sphere's layers as arcs. With rings: a
/// uniform lattice, fluid outside the ringed sphere and boundary particles inside it within the
/// kernel support of its surface (RingedSphere below).
System<2> sphere_gap(const SphereGapSpec& spec);

/// The sphere of a SphereGapSpec with its rings, displaced by dz along the axis: the signed
/// distance of a meridian point from its surface (the union of the sphere and the ring sections),
/// and the height of its lowest point at a radius.
class RingedSphere {
 public:
  explicit RingedSphere(const SphereGapSpec& spec);
  /// > 0 outside; `normal` (if given) the outward unit normal of the nearest part.
  [[nodiscard]] double signed_distance(const Vec<2>& x, double dz, Vec<2>* normal = nullptr) const;
  /// The lowest z of the body at radius r (the local gap to the plane or mid-plane).
  [[nodiscard]] double surface_height(double r, double dz) const;
  /// The ring sections' centres in the meridian half-plane r >= 0, at dz = 0.
  [[nodiscard]] const std::vector<Vec<2>>& ring_centres() const noexcept;
  /// How far the rings reach below the smooth sphere (their radius; 0 smooth).
  [[nodiscard]] double ring_height() const noexcept { return ring_radius_; }

 private:
  double radius_, centre_z_, ring_radius_;
  std::vector<Vec<2>> rings_;  ///< ring-section centres at dz = 0
};

/// The Reynolds (thin-film) squeeze flow under the sphere of `spec` moving at `spec.speed`, at
/// meridian point (r, z) inside the gap: with h(r) the local gap, zeta = z / h, V the speed and
/// h' = dh/dr, volume balance gives the mean radial speed r V / (2 h); on the film's profile
/// (no slip on the sphere; no slip on the plane or free slip on the mid-plane)
///   no-slip plane:  u_r = 3 r V zeta (1 - zeta) / h,      u_z = -3 V [2 g - r zeta^2 (1 - zeta) h' / h],
///                   g = zeta^2 / 2 - zeta^3 / 3;
///   mid-plane:      u_r = 3 r V (1 - zeta^2) / (4 h),     u_z = -(3/4) V [2 f - r zeta (1 - zeta^2) h' / h],
///                   f = zeta - zeta^3 / 3,
/// (u_z from continuity, -V on the sphere and 0 on the plane), and the pressure from
/// dp/dr = -C r V / h^3 (C = 6 mu no slip, 3 mu / 2 on the mid-plane) with p(R_d) = 0.
struct FilmFlow {
  Vec<2> velocity;
  double pressure;  ///< [Pa] gauge
};
class LubricationField {
 public:
  explicit LubricationField(const SphereGapSpec& spec);
  [[nodiscard]] FilmFlow at(double r, double z) const;
  [[nodiscard]] double gap(double r) const;  ///< h(r), sphere surface to the plane [m]

 private:
  SphereGapSpec spec_;
  std::vector<double> pressure_;  ///< on a uniform grid in r over [0, R_d]
};

}  // namespace pendular::sph

namespace pendular::sph {

/// 3D: a sphere (body 0) of radius R whose lowest point is `gap` above a no-slip plane z = 0
/// (body 1), liquid in the gap out to `domain_radius`, on one quarter (mirrors x = 0, y = 0).
/// The plane may carry roughness: hemispherical asperities of radius `asperity_radius` on a
/// square grid of pitch `asperity_pitch` (0: smooth), the case the r-z geometry cannot hold.
/// The sphere moves down at `speed`, prescribed, or starts at that speed free with `mass` (> 0:
/// the quarter's, a quarter of the sphere's, as the force is the quarter's). Cubic lattice of
/// spacing dx; boundary points are the lattice points within the support behind each surface,
/// with its normal and depth.
struct RoughSphereSpec {
  FluidProperties fluid;
  Numerics numerics;
  double radius;
  double gap;
  double domain_radius;
  double speed;
  double asperity_radius = 0.0;
  double asperity_pitch = 0.0;
  double mass = 0.0;
};
System<3> sphere_gap_3d(const RoughSphereSpec& spec);

}  // namespace pendular::sph
