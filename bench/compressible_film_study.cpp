// Not a timing: the compressible Reynolds film of a case against the liquid's stiffness, printed
// as a Markdown table (docs/sph.md quotes it):
//   compressible_film_study CASE.toml V0 [C0/v0 ...]
// Each row is the film at Tait stiffness B = rho0 (f v0)^2 / 7 (f the C0 factor; "inf": the rigid
// limit, f = 1e5), the SPH's cavitation floor of -1 atm and its lubrication start, the case's
// domain radius.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "pendular/errors.hpp"
#include "reference/compressible_film.hpp"
#include "src/case_io.hpp"

using namespace pendular;

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: compressible_film_study CASE.toml V0 [C0/v0 ...]\n");
    return 2;
  }
  try {
    const Case c = load_case({std::string(argv[1]), {}, {}});
    const double v0 = std::strtod(argv[2], nullptr);
    std::vector<std::string> factors;
    for (int i = 3; i < argc; ++i) factors.emplace_back(argv[i]);
    if (factors.empty()) factors = {"400", "600", "1200", "1900", "2400", "inf"};
    std::printf(
        "\n%s at v0 = %g m/s, St = %.3g, h0 = %g um, R_d = %g mm, p_c = -1 atm\n\n"
        "| C0 / v0 | B [MPa] | outcome | closest gap [um] | at [ms] | peak p [MPa] | rho / rho0 there | largest "
        "recoil [v0] | e | steps | wall [s] |\n|---|---|---|---|---|---|---|---|---|---|---|\n",
        argv[1], v0, stokes_number(c, v0), 1e6 * c.liquid.film_thickness, 1e3 * c.model.domain_radius.value_or(0.0));
    for (const std::string& f : factors) {
      const double factor = f == "inf" ? 1e5 : std::strtod(f.c_str(), nullptr);
      const double C0 = factor * v0;
      CompressibleFilmSpec s = compressible_film_of(c, c.liquid.density * C0 * C0 / 7.0);
      s.cavitation_pressure = -101325.0;
      const auto start = std::chrono::steady_clock::now();
      const CompressibleFilmResult r = solve_compressible_film(s, v0);
      const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      std::printf("| %s | %.4g | %s | %.4g | %.4g | %.4g | %.4f | %.3g | %s | %ld | %.2f |\n", f.c_str(),
                  1e-6 * s.stiffness, r.outcome.c_str(), 1e6 * r.closest_gap, 1e3 * r.closest_time,
                  1e-6 * r.peak_pressure, r.peak_density_ratio, r.peak_recoil_speed / v0,
                  r.outcome == "rebound" ? std::to_string(r.e).c_str() : "-", r.stats.steps, wall);
    }
  } catch (const InputError& e) {
    std::fprintf(stderr, "compressible_film_study: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "compressible_film_study: %s\n", e.what());
    return 1;
  }
  return 0;
}
