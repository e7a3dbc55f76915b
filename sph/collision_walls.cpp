#include "sph/collision_walls.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include <fmt/format.h>

#include "pendular/errors.hpp"
#include "src/collision_model.hpp"

namespace pendular::sph {
namespace {

bool interlocking(const SphRun& run) { return run.rough_pair() && run.pair3.alignment == Alignment::interlocking; }

/// The fluid particles deeper than this inside a wall fail the run.
double allowed_depth(const SphRun& run) { return 0.5 * run.spec.numerics.spacing; }

/// The fluid in a film thinner than the particles resolve leaves the model (beside what the set-up
/// already removes), each particle counted in `removed` as it goes.
template <int D, class InThinFilm>
void keep_out_of_thin_film(System<D>& system, InThinFilm in_thin_film, const std::shared_ptr<long>& removed) {
  auto outer_keep = [outer = system.keep_fluid](const Vec<D>& x, const std::vector<RigidBody<D>>& bodies) {
    return !outer || outer(x, bodies);
  };
  system.keep_fluid = [outer_keep, in_thin_film](const Vec<D>& x, const std::vector<RigidBody<D>>& bodies) {
    return outer_keep(x, bodies) && !in_thin_film(x, bodies);
  };
  system.on_removed = [outer_keep, outer_removed = system.on_removed, in_thin_film, removed](
                          const Vec<D>& x, const std::vector<RigidBody<D>>& bodies) {
    if (outer_removed) outer_removed(x, bodies);
    if (outer_keep(x, bodies) && in_thin_film(x, bodies)) ++*removed;  // left for the film, not the outlet
  };
}

}  // namespace

double gap_factor(const SphRun& run) { return run.sphere_sphere ? 2.0 : 1.0; }

double tip_reach(const SphRun& run) {
  if (run.rough_pair()) return (interlocking(run) ? 1.0 : 2.0) * run.pair3.asperity_radius;
  return 2.0 * run.spec.ring_radius;
}

template <int D>
PairMotion pair_motion(const SphRun& run, const std::vector<RigidBody<D>>& bodies) {
  constexpr int z = D - 1;
  const RigidBody<D>& upper = bodies[0];
  if (!run.sphere_sphere) return {run.spec.gap + upper.displacement[z], upper.velocity[z]};
  const bool image = !interlocking(run);
  const double lower_displacement = image ? -upper.displacement[z] : bodies[1].displacement[z];
  const double lower_velocity = image ? -upper.velocity[z] : bodies[1].velocity[z];
  return {2.0 * run.spec.gap + upper.displacement[z] - lower_displacement, upper.velocity[z] - lower_velocity};
}

template PairMotion pair_motion<2>(const SphRun&, const std::vector<RigidBody<2>>&);
template PairMotion pair_motion<3>(const SphRun&, const std::vector<RigidBody<3>>&);

void add_collision_physics(const SphRun& run, System<2>& system, const std::shared_ptr<long>& thin_removed) {
  if (run.settings.stage != SphStage::collision) return;
  if (traits(run.c.model.contact).has_contact_phase) {
    auto model = std::make_shared<const CollisionModel>(run.c, run.v0);
    const double reach = tip_reach(run), gap = run.spec.gap;
    system.bodies[0].contact = [model, reach, gap](const Vec<2>& displacement, const Vec<2>& velocity) {
      Vec<2> f = Vec<2>::Zero();
      const double overlap = reach - 2.0 * (gap + displacement[1]);  // the sphere against its mirror image
      if (overlap > 0.0) f[1] = model->contact_force(overlap, -2.0 * velocity[1]);
      return f;
    };
  }
  if (run.settings.thin_film == ThinFilm::remove) {
    const double thin = run.settings.thin_film_gap * run.spec.numerics.spacing;
    auto body = std::make_shared<const RingedSphere>(run.spec);
    // the local gap: the vertical one under the smooth sphere; with rings the distances to the body
    // and to the mid-plane added (under a ring's flank the vertical gap overstates the gap)
    const bool rings = run.spec.ring_radius > 0.0;
    auto in_thin_film = [body, thin, rings](const Vec<2>& x, const std::vector<RigidBody<2>>& bodies) {
      const double dz = bodies[0].displacement[1];
      const double gap = rings ? std::min(body->surface_height(x[0], dz), body->signed_distance(x, dz) + x[1])
                               : body->surface_height(x[0], dz);
      return gap <= thin;
    };
    keep_out_of_thin_film<2>(system, in_thin_film, thin_removed);
  }
}

void add_collision_physics(const SphRun& run, System<3>& system, const std::shared_ptr<long>& thin_removed) {
  if (run.settings.stage != SphStage::collision) return;
  if (traits(run.c.model.contact).has_contact_phase) {
    auto model = std::make_shared<const CollisionModel>(run.c, run.v0);
    const double reach = tip_reach(run);
    // the contact's force on the computed quarter of each sphere: a quarter of the pair's
    system.pair_contact = [model, reach, run](std::vector<RigidBody<3>>& bodies) {
      const PairMotion m = pair_motion(run, bodies);
      const double overlap = reach - m.gap;
      const double f = overlap > 0.0 ? 0.25 * model->contact_force(overlap, -m.rate) : 0.0;
      bodies[0].contact_force = Vec<3>(0.0, 0.0, f);
      if (bodies.size() > 1) bodies[1].contact_force = Vec<3>(0.0, 0.0, -f);
    };
  }
  if (run.settings.thin_film == ThinFilm::remove) {
    const double thin = run.settings.thin_film_gap * run.spec.numerics.spacing;
    auto upper = std::make_shared<const AsperitySphere>(upper_sphere(run.pair3));
    auto lower = std::make_shared<const AsperitySphere>(lower_sphere(run.pair3));
    const bool pair = interlocking(run);
    // the local half gap: the distances to the two walls added (central: the sphere and the
    // mid-plane; interlocking: half the distances to both spheres)
    auto in_thin_film = [upper, lower, pair, thin](const Vec<3>& x, const std::vector<RigidBody<3>>& bodies) {
      const double to_upper = upper->signed_distance(x, bodies[0].displacement[2]);
      const double half_gap =
          pair ? 0.5 * (to_upper + lower->signed_distance(x, bodies[1].displacement[2])) : to_upper + x[2];
      return half_gap <= thin;
    };
    keep_out_of_thin_film<3>(system, in_thin_film, thin_removed);
  }
}

template <int D>
void instantaneous_rebound(const SphRun& run, Solver<D>& solver) {
  constexpr int z = D - 1;
  const double e_dry = run.c.restitution_dry;
  if (!interlocking(run)) {  // the sphere against its mirror image
    Vec<D> v = solver.body(0).velocity;
    v[z] *= -e_dry;
    solver.set_body_velocity(0, v);
    return;
  }
  Vec<D> upper = solver.body(0).velocity, lower = solver.body(1).velocity;
  const double centre = 0.5 * (upper[z] + lower[z]), relative = upper[z] - lower[z];
  upper[z] = centre - 0.5 * e_dry * relative;
  lower[z] = centre + 0.5 * e_dry * relative;
  solver.set_body_velocity(0, upper);
  solver.set_body_velocity(1, lower);
}

template void instantaneous_rebound<2>(const SphRun&, Solver<2>&);
template void instantaneous_rebound<3>(const SphRun&, Solver<3>&);

template <int D>
WallCheck<D>::WallCheck(const SphRun& run) : run_(run) {
  if constexpr (D == 2) {
    rz_.emplace(run.spec);
  } else if (run.rough_pair()) {
    upper_.emplace(upper_sphere(run.pair3));
    if (interlocking(run)) lower_.emplace(lower_sphere(run.pair3));
  }
}

template <int D>
void WallCheck<D>::operator()(const Solver<D>& s) const {
  if (!rz_ && !upper_) return;
  const double limit = allowed_depth(run_);
  // the 3D pair's walls are checked inside the rim, a kernel from the pressure outlet, where the fluid's
  // pressure can hold them off (the rim's overrun fluid leaves with the outflow: sph/rough_pair.cpp)
  const double reach =
      run_.spec.domain_radius - (D == 3 ? 2.0 * run_.spec.numerics.h_ratio * run_.spec.numerics.spacing : 0.0);
  for (std::size_t i = 0; i < s.fluid_count(); ++i) {
    const Vec<D>& x = s.position(i);
    if (x.template head<D - 1>().norm() > reach) continue;  // the outflow past the walls' edge
    double into_sphere = 0.0, into_other = 0.0;
    if constexpr (D == 2) {
      into_sphere = -rz_->signed_distance(x, s.body(0).displacement[1]);
      into_other = run_.sphere_sphere ? 0.0 : -x[1];  // the plane of a sphere-plane run
    } else {
      into_sphere = -upper_->signed_distance(x, s.body(0).displacement[2]);
      if (lower_) into_other = -lower_->signed_distance(x, s.body(1).displacement[2]);
    }
    const double depth = std::max(into_sphere, into_other);
    if (depth <= limit) continue;
    const char* wall =
        into_sphere >= into_other ? (D == 2 ? "sphere" : "upper sphere") : (D == 2 ? "plane" : "lower sphere");
    const std::string at =
        D == 2 ? fmt::format("(r, z) = ({:.4g}, {:.4g})", 1e6 * x[0], 1e6 * x[1])
               : fmt::format("(x, y, z) = ({:.4g}, {:.4g}, {:.4g})", 1e6 * x[0], 1e6 * x[1], 1e6 * x[D - 1]);
    // the particle's own state tells a fluid too soft to hold it out (its density near rho0) from
    // one whose density ran away and threw it (tens of rho0, km/s)
    throw NumericalError(fmt::format(
        "SPH: fluid particle {} at {} um is {:.3g} um inside the {} at t = {:.6g} s (gap {:.4g} um, step {}; the "
        "particle at {:.3g} rho0, {:.3g} Pa, {:.3g} m/s): the fluid's pressure did not keep it out of the wall, so "
        "the run has no e; stiffen the fluid (raise sph.c0_factor, now {}: its sound speed is {:.4g} v0) or use a "
        "finer sph.spacing (now {} m)",
        i, at, 1e6 * depth, wall, s.time(), 1e6 * pair_motion(run_, s.system().bodies).gap, s.statistics().steps,
        s.density(i) / run_.spec.fluid.density, s.pressure(i), s.velocity(i).norm(), run_.settings.c0_factor,
        run_.spec.fluid.sound_speed / run_.v0, run_.spec.numerics.spacing));
  }
}

template class WallCheck<2>;
template class WallCheck<3>;

}  // namespace pendular::sph
