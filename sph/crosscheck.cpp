#include "sph/crosscheck.hpp"

#include <algorithm>
#include <numeric>

#include "reference/reference_solver.hpp"

namespace pendular::sph {

pendular::Case reference_case(const FreeSphereCase& c) {
  pendular::Case ref;
  ref.name = "sph-free-sphere";
  ref.striker.radius = ref.target.radius = c.spec.radius;
  ref.striker.density = ref.target.density = c.sphere_density;
  ref.liquid.viscosity = c.spec.fluid.viscosity;
  // no liquid.density: the truncated law has no liquid inertia, and the SPH fluid's density is
  // often scaled (density_scale) beyond any real liquid's
  ref.liquid.film_thickness = 2.0 * c.spec.gap;
  ref.model.lubrication = Lubrication::truncated;
  ref.model.domain_radius = c.spec.domain_radius;
  ref.model.min_separation = MinSeparation::constant;
  ref.model.roughness = 1e-9;  // far below any gap the SPH run reaches
  validate(ref);
  return ref;
}

std::vector<FreeSphereState> reference_states(const pendular::Case& ref, const FreeSphereCase& c,
                                              std::span<const double> times) {
  std::vector<FreeSphereState> states(times.size());
  if (times.empty()) return states;
  // the observer takes its times in ascending order; the answers go back in the caller's
  std::vector<std::size_t> order(times.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return times[a] < times[b]; });
  ReferenceObserver observer;
  for (std::size_t i : order) observer.times.push_back(times[i]);
  std::size_t next = 0;
  observer.observe = [&](const ReferenceSample& s) {
    states[order[next++]] = {s.gap, s.y[state::v_striker] - s.y[state::v_target]};
  };
  // the solve ends at the last time, as a solve to that time alone does
  pendular::Case at = ref;
  at.model.time_limit = observer.times.back();
  solve_reference(at, c.approach_speed, &observer);
  return states;
}

FreeSphereState reference_state(const pendular::Case& ref, const FreeSphereCase& c, double t) {
  return reference_states(ref, c, std::span<const double>(&t, 1)).front();
}

}  // namespace pendular::sph
