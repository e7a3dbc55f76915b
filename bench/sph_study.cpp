// The resolution studies of the SPH verification ladder, printed as Markdown tables:
//   sph_study [rest|couette|poiseuille|pipe|stefan|plates|sphere|free|all] [resolution ...]
// Each rung runs at the resolutions given (particles across / gap in spacings), or its defaults.
// The tests (tests/test_sph_flows.cpp) run the coarse end of each.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>
#include <vector>

#include "sph/crosscheck.hpp"

using namespace pendular::sph;

namespace {

using Flow = ChannelUnits;

void rest(const std::vector<int>& res) {
  std::printf(
      "\n| rest (jittered 2 %%, density noise 0.1 %%), across | max speed / C0 after 2 L^2/nu, planar | r-z pipe "
      "|\n|---|---|---|\n");
  for (int n : res) {
    const Flow f{n};
    auto noisy = [&](System<2> sys) {
      std::mt19937 rng(7);
      std::uniform_real_distribution<double> shift(-0.02 * f.dx(), 0.02 * f.dx()), noise(-1e-3, 1e-3);
      for (std::size_t i = 0; i < sys.x.size(); ++i) {
        if (sys.body[i] >= 0) continue;
        sys.x[i] += Vec<2>(shift(rng), shift(rng));
        sys.rho[i] *= 1.0 + noise(rng);
      }
      Solver<2> s(std::move(sys));
      s.advance_to(2.0 * f.viscous_time());
      return s.max_fluid_speed() / f.c0();
    };
    ChannelSpec channel_spec{f.fluid(), {}, n, 12, 0.0, 0.0};
    channel_spec.numerics.spacing = f.dx();
    PipeSpec pipe_spec{f.fluid(), {}, n, 12, 0.0};
    pipe_spec.numerics.spacing = f.dx();
    std::printf("| %d | %.2e | %.2e |\n", n, noisy(channel<2>(channel_spec)), noisy(pipe(pipe_spec)));
  }
}

void couette(const std::vector<int>& res) {
  std::printf("\n| Couette, across | max error / V at t = 0.02, 0.1, 0.5 L^2/nu |\n|---|---|\n");
  for (int n : res) {
    const Flow f{n};
    ChannelSpec spec{{f.rho, f.nu * f.rho, f.c0()}, {}, n, 12, f.u_max(), 0.0};
    spec.numerics.spacing = f.dx();
    Solver<2> s(channel<2>(spec));
    std::printf("| %d |", n);
    for (double t : {0.02, 0.1, 0.5}) {
      s.advance_to(t * f.width * f.width / f.nu);
      std::printf(
          " %.4f",
          max_velocity_error(
              s, 0, 1, [&](double y) { return couette_velocity(f.u_max(), f.nu, f.width, y, s.time()); }, f.u_max()));
    }
    std::printf(" |\n");
  }
}

void poiseuille(const std::vector<int>& res) {
  std::printf("\n| Poiseuille (planar), across | max error / u_max at t = 1.5 L^2/nu |\n|---|---|\n");
  for (int n : res) {
    const Flow f{n};
    ChannelSpec spec{{f.rho, f.nu * f.rho, f.c0()}, {}, n, 12, 0.0, 8.0 * f.nu * f.u_max() / (f.width * f.width)};
    spec.numerics.spacing = f.dx();
    Solver<2> s(channel<2>(spec));
    const double t = 1.5 * f.width * f.width / f.nu;
    s.advance_to(t);
    std::printf("| %d | %.4f |\n", n,
                max_velocity_error(
                    s, 0, 1, [&](double y) { return poiseuille_velocity(spec.body_acceleration, f.nu, f.width, y, t); },
                    f.u_max()));
  }
}

void pipe_flow(const std::vector<int>& res) {
  std::printf(
      "\n| Hagen-Poiseuille (r-z), across the radius | max error / u_max | next to the axis |\n|---|---|---|\n");
  for (int n : res) {
    const Flow f{n};
    PipeSpec spec{{f.rho, f.nu * f.rho, f.c0()}, {}, n, 12, 4.0 * f.nu * f.u_max() / (f.width * f.width)};
    spec.numerics.spacing = f.dx();
    Solver<2> s(pipe(spec));
    const double t = 1.5 * f.width * f.width / f.nu;
    s.advance_to(t);
    auto exact = [&](double r) { return hagen_poiseuille_velocity(spec.body_acceleration, f.nu, f.width, r, t); };
    double axis = 0.0;
    for (std::size_t i = 0; i < s.fluid_count(); ++i) {
      if (s.position(i)[0] < f.dx())
        axis = std::max(axis, std::abs(s.velocity(i)[1] - exact(s.position(i)[0])) / f.u_max());
    }
    std::printf("| %d | %.4f | %.4f |\n", n, max_velocity_error(s, 1, 0, exact, f.u_max()), axis);
  }
}

void stefan(const std::vector<int>& res) {
  std::printf("\n| Stefan squeeze film, h / dx | F / F_Stefan, R = 10 h | R = 20 h |\n|---|---|---|\n");
  for (int n : res) {
    std::printf("| %d |", n);
    for (double ratio : {10.0, 20.0}) {
      const StefanCase c = stefan_case(n, ratio);
      Solver<2> s(disks(c.spec));
      std::printf(" %.4f",
                  mean_force_ratio(s, 1, c.settle_time, c.end_time, [&](double t) { return stefan_force(c.spec, t); }));
    }
    std::printf(" |\n");
  }
}

void plates(const std::vector<int>& res) {
  std::printf("\n| planar squeeze film, h / dx | F / F_Stefan (4 mu V L^3 / h^3), L = 10 h |\n|---|---|\n");
  for (int n : res) {
    const StefanCase c = stefan_case(n, 10.0, true);
    Solver<2> s(disks(c.spec));
    std::printf("| %d | %.4f |\n", n,
                mean_force_ratio(s, 1, c.settle_time, c.end_time, [&](double t) { return stefan_force(c.spec, t); }));
  }
}

void sphere(const std::vector<int>& res) {
  std::printf(
      "\n| sphere-plane, h / dx | F / F_truncated (R = 100 h, R_d = 19 h) | particles | steps |\n|---|---|---|---|\n");
  for (int n : res) {
    const SphereGapCase c = sphere_plane_case(n);
    Solver<2> s(sphere_gap(c.spec));
    const double ratio =
        mean_force_ratio(s, 0, c.settle_time, c.end_time, [&](double t) { return truncated_force(c.spec, t); });
    std::printf("| %d | %.4f | %zu | %ld |\n", n, ratio, s.particle_count(), s.statistics().steps);
  }
}

void free_sphere(const std::vector<int>& res) {
  std::printf(
      "\n| free sphere, h0 / dx | max |v - v_ref| / v0 | v_end / v0 (SPH, reference) | gap_end [um] (SPH, reference) "
      "|\n|---|---|---|---|\n");
  for (int n : res) {
    const FreeSphereCase c = free_sphere_case(n);
    Solver<2> s(sphere_gap(c.spec));
    const pendular::Case ref = reference_case(c);
    // the SPH states at 20 instants, then the reference at the same instants from one solve
    std::vector<double> times;
    std::vector<FreeSphereState> sph_states;
    for (int i = 1; i <= 20; ++i) {
      s.advance_to(i / 20.0 * c.end_time);
      times.push_back(s.time());
      sph_states.push_back(free_sphere_state(c, s));
    }
    const std::vector<FreeSphereState> refs = reference_states(ref, c, times);
    double worst = 0.0;
    for (std::size_t k = 0; k < times.size(); ++k) {
      worst = std::max(worst, std::abs(sph_states[k].approach_speed - refs[k].approach_speed) / c.approach_speed);
    }
    const FreeSphereState a = sph_states.back(), b = refs.back();
    std::printf("| %d | %.4f | %.4f, %.4f | %.2f, %.2f |\n", n, worst, a.approach_speed / c.approach_speed,
                b.approach_speed / c.approach_speed, a.gap * 1e6, b.gap * 1e6);
  }
}

}  // namespace

int main(int argc, char** argv) {
  const std::string which = argc > 1 ? argv[1] : "all";
  std::vector<int> given;
  for (int i = 2; i < argc; ++i) given.push_back(std::atoi(argv[i]));
  auto or_default = [&](std::vector<int> d) { return given.empty() ? d : given; };
  const bool all = which == "all";
  if (all || which == "rest") rest(or_default({10, 20, 40}));
  if (all || which == "couette") couette(or_default({10, 20, 40}));
  if (all || which == "poiseuille") poiseuille(or_default({10, 20, 40}));
  if (all || which == "pipe") pipe_flow(or_default({10, 20, 40}));
  if (all || which == "stefan") stefan(or_default({5, 10, 20}));
  if (all || which == "plates") plates(or_default({5, 10, 20}));
  if (all || which == "sphere") sphere(or_default({3, 5, 10, 20}));
  if (all || which == "free") free_sphere(or_default({6, 8, 12, 16}));
  return 0;
}
