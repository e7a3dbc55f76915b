#pragma once
/// The walls of a collision run: the pair's surface gap and its rate from the bodies, the solid
/// contact on the surfaces or on the tips of their rings or asperities through the case's
/// contact law, the liquid left in a gap thinner than the particles resolve, and the check that
/// no fluid got into a wall. For the r-z sphere and its mirror image (sph/setups.hpp) and for the
/// 3D rough pair (sph/rough_pair.hpp).
#include <memory>
#include <optional>
#include <vector>

#include "sph/collision_plan.hpp"
#include "sph/rough_pair.hpp"
#include "sph/setups.hpp"
#include "sph/solver.hpp"

namespace pendular::sph {

/// The surface gap H of the smooth spheres [m] and its rate dH/dt [m/s].
struct PairMotion {
  double gap;
  double rate;
};

/// Surface gap per sphere-to-plane gap: 2 for a pair (spec.gap is half theirs), 1 for a plane.
double gap_factor(const SphRun& run);
/// The surface gap at which the solids first touch: 0 smooth; rings or central asperities tip on
/// tip, twice their radius; interlocking asperities a tip on the other surface, their radius.
double tip_reach(const SphRun& run);
/// The pair's surface gap and its rate: the upper sphere (body 0) against its mirror image (r-z,
/// the central alignment) or against body 1 (the interlocking alignment); against the fixed plane
/// in a sphere-plane run.
template <int D>
PairMotion pair_motion(const SphRun& run, const std::vector<RigidBody<D>>& bodies);

/// The collision stage's additions to the set-up (none for an approach run): the case's solid contact (Hertz or
/// Kuwabara-Kono through the reference's kernels, for the overlap of the tips and its rate; the
/// instantaneous rebound is applied by instantaneous_rebound) and, with thin_film = "remove",
/// the fluid in a local half gap below thin_film_gap spacings taken out (counted in
/// `thin_removed`).
void add_collision_physics(const SphRun& run, System<2>& system, const std::shared_ptr<long>& thin_removed);
void add_collision_physics(const SphRun& run, System<3>& system, const std::shared_ptr<long>& thin_removed);

/// The case's instantaneous contact: the relative speed reversed and scaled by e_dry, the centre
/// of mass's speed kept.
template <int D>
void instantaneous_rebound(const SphRun& run, Solver<D>& solver);

/// Fails the run (NumericalError, saying where and what to change) if a fluid particle within the
/// domain radius (where the walls are; the 3D pair's inside R_d - 2h, clear of the rim where the
/// open boundary holds p = 0) is deeper than half a spacing inside a wall: the sphere
/// and its rings or asperities, the plane of a sphere-plane run, the other sphere of the
/// interlocking pair (a mirror lets nothing through). The 3D rough-plane approach is not checked
/// (it stops far from contact).
template <int D>
class WallCheck {
 public:
  explicit WallCheck(const SphRun& run);
  void operator()(const Solver<D>& solver) const;

 private:
  const SphRun& run_;
  std::optional<RingedSphere> rz_;
  std::optional<AsperitySphere> upper_, lower_;  ///< the rough pair (lower: interlocking only)
};

}  // namespace pendular::sph
