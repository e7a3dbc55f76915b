#pragma once
/// The particle system of the SPH module: fluid particles, the boundary particles of rigid
/// bodies, and the geometry they live in (planar 2D, r-z axisymmetric, or 3D).
///
/// In r-z (D = 2, coordinates (r, z)) each particle stands for a ring: its mass is the ring's,
/// m = 2 pi r rho A, and its meridian area A = m / (2 pi r rho) is the weight of the 2D sums
/// (the areal mass m / (2 pi r) of Garcia-Senz et al. 2009 and of Spheral's RZ hydro).
#include <array>
#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "sph/tait.hpp"
#include "sph/vec.hpp"

namespace pendular::sph {

enum class Geometry { planar, axisymmetric, spatial };

/// A rigid body carrying boundary particles; it only translates (a head-on collision).
template <int D>
struct RigidBody {
  std::string name;
  Vec<D> velocity = Vec<D>::Zero();      ///< [m/s]
  Vec<D> displacement = Vec<D>::Zero();  ///< from its starting position [m]
  /// Kinematic body: its velocity as a function of time. Empty: free if mass > 0, else fixed.
  std::function<Vec<D>(double)> prescribed_velocity;
  double mass = 0.0;  ///< [kg] (r-z: the whole body), > 0 for a free body
  /// Axes a free body may move along (r-z: only z, or axisymmetry breaks).
  Vec<D> free_axes = Vec<D>::Ones();
  Vec<D> fluid_force = Vec<D>::Zero();  ///< force of the fluid on the body, last evaluation [N]
  /// A free body's solid contact: the force on it for its displacement and velocity (empty: none).
  std::function<Vec<D>(const Vec<D>& displacement, const Vec<D>& velocity)> contact;
  Vec<D> contact_force = Vec<D>::Zero();  ///< the contact's force, last evaluation [N]

  [[nodiscard]] bool is_free() const { return !prescribed_velocity && mass > 0.0; }
  /// A free body's acceleration from the fluid and its contact, along its free axes.
  [[nodiscard]] Vec<D> acceleration() const { return (fluid_force + contact_force).cwiseProduct(free_axes) / mass; }
};

/// A symmetry plane x[axis] = position: particles near it are mirrored (normal velocity
/// reversed, tangential kept: free slip). The r-z axis is the mirror r = 0.
struct Mirror {
  int axis;
  double position;
  int side = +1;  ///< the fluid lies where side (x[axis] - position) > 0
};

/// A periodic direction [lower, upper).
struct Periodic {
  int axis;
  double lower;
  double upper;
};

struct FluidProperties {
  double density;      ///< rho0 [kg/m^3]
  double viscosity;    ///< mu [Pa s]
  double sound_speed;  ///< C0 [m/s]
};

struct Numerics {
  double spacing;        ///< initial particle spacing dx [m]
  double h_ratio = 1.3;  ///< smoothing length h / dx
  double delta = 0.1;    ///< delta-SPH coefficient (Antuono et al. 2010)
  double cfl = 0.3;      ///< acoustic Courant number: dt <= cfl h / (c_max + |v|_max)
  /// dt <= viscous_factor (2 / D) h^2 / nu: 0.125 h^2 / nu in 2D (PySPH, GPUSPH); in 3D the
  /// normalised Morris operator with 0.125 went unstable in the rest test, 0.083 is stable
  double viscous_factor = 0.125;
  /// The viscous step limit viscous_factor (2 / D) h^2 / nu of a D-dimensional run.
  [[nodiscard]] double viscous_step(int dimensions, double h, double nu) const noexcept {
    return viscous_factor * (2.0 / dimensions) * h * h / nu;
  }
  double force_factor = 0.25;  ///< dt <= force_factor sqrt(h / |a|_max)
  double skin = 0.15;          ///< Verlet-list skin, as a fraction of the kernel support
  /// No slip: the wall particle b takes u_b = v_w - (d_b / d_a)(u_a - v_w) for fluid particle a
  /// (Morris, Fox & Zhu 1997), the factor 1 + d_b / d_a capped at this (2: the plain mirror).
  double no_slip_cap = 4.0;
  /// The fluid's pressure is not below this [Pa] (cavitation: a liquid holds at most this
  /// tension; WCSPH's tensile instability is kept out of a separating film with it). -inf: none.
  double pressure_floor = -std::numeric_limits<double>::infinity();
  /// Scale the Morris viscous term by its discrete response to a quadratic (see sph/solver.hpp).
  bool normalise_laplacian = true;
};

/// Everything that defines a run; particles are filled by a setup (sph/setups.hpp).
template <int D>
struct System {
  Geometry geometry = D == 3 ? Geometry::spatial : Geometry::planar;
  FluidProperties fluid{};
  Numerics numerics{};
  Vec<D> body_acceleration = Vec<D>::Zero();  ///< g on the fluid [m/s^2]
  std::vector<Mirror> mirrors;
  std::vector<Periodic> periodic;
  std::vector<RigidBody<D>> bodies;
  /// Fluid particles for which this is false are removed in the step they become so (outflow past
  /// the truncated domain, liquid squeezed below what the particles resolve); it sees the bodies as
  /// they are then, and is asked again at will: no side effects. Empty: none removed.
  std::function<bool(const Vec<D>&, const std::vector<RigidBody<D>>&)> keep_fluid;
  /// Called once for each fluid particle removed, where it was (to count the reasons). Empty: none.
  std::function<void(const Vec<D>&, const std::vector<RigidBody<D>>&)> on_removed;
  /// Open boundary: fluid particles where this is true are held at p = 0 (rho = rho0), so the
  /// pressure vanishes at the edge of a truncated domain as the lubrication law assumes.
  std::function<bool(const Vec<D>&)> pressure_outlet;
  /// Solid contact between free bodies (two free spheres): sets their contact_force from all the
  /// bodies' states, after each body's own `contact`. Empty: none.
  std::function<void(std::vector<RigidBody<D>>&)> pair_contact;

  // Particles, in any order (the solver puts the fluid first).
  std::vector<Vec<D>> x, v;
  std::vector<double> rho, mass;
  std::vector<int> body;  ///< -1 fluid, else the index of the body the particle belongs to
  /// Boundary particles: the wall surface's unit normal (into the fluid) and the particle's
  /// depth behind the surface [m]; they place the wall for the no-slip extrapolation.
  std::vector<Vec<D>> normal;
  std::vector<double> depth;

  [[nodiscard]] double smoothing_length() const { return numerics.h_ratio * numerics.spacing; }
  [[nodiscard]] TaitEquation eos() const { return {fluid.density, fluid.sound_speed}; }
  [[nodiscard]] bool axisymmetric() const { return geometry == Geometry::axisymmetric; }

  /// Adds a fluid particle of meridian area (r-z), area (planar) or volume (3D) `measure` at rest.
  void add_fluid(const Vec<D>& at, double measure) { add(at, measure, -1, Vec<D>::Zero(), 0.0); }
  /// Adds a boundary particle of `body` (velocity that of the body) at `depth` behind the wall
  /// surface whose normal (into the fluid) is `n`.
  void add_wall(const Vec<D>& at, double measure, int body_index, const Vec<D>& n, double depth_) {
    add(at, measure, body_index, n.normalized(), depth_);
  }

 private:
  void add(const Vec<D>& at, double measure, int b, const Vec<D>& n, double d) {
    normal.push_back(n);
    depth.push_back(d);
    const double ring = geometry == Geometry::axisymmetric ? 2.0 * 3.141592653589793 * at[0] : 1.0;
    x.push_back(at);
    v.push_back(Vec<D>::Zero());
    rho.push_back(fluid.density);
    mass.push_back(fluid.density * measure * ring);
    body.push_back(b);
  }
};

}  // namespace pendular::sph
