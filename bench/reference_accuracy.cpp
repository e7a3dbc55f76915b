// Accuracy study of the CVODE reference against the closed form: the largest |de|
// over St 0.3-100 (24 log-spaced points) for each model combination, per CVODE tolerance, and
// the mean steps per collision. Prints a Markdown table. Usage: reference_accuracy
#include <cmath>
#include <cstdio>

#include "reference/closed_form.hpp"
#include "reference/reference_solver.hpp"
#include "src/presets.hpp"

using namespace pendular;

int main() {
  struct Combination {
    const char* preset;
    Lubrication law;
    MinSeparation crit;
    ContactLaw contact;
    Damping damping;
  };
  const Combination combinations[] = {
      {"stainless-steel-smooth", Lubrication::davis, MinSeparation::glass_transition, ContactLaw::hertz,
       Damping::liggghts},
      {"stainless-steel-smooth", Lubrication::davis, MinSeparation::constant, ContactLaw::hertz, Damping::liggghts},
      {"stainless-steel-smooth", Lubrication::davis, MinSeparation::max, ContactLaw::hertz, Damping::liggghts},
      {"stainless-steel-smooth", Lubrication::reynolds, MinSeparation::glass_transition, ContactLaw::hertz,
       Damping::liggghts},
      {"stainless-steel-smooth", Lubrication::reynolds, MinSeparation::constant, ContactLaw::hertz, Damping::liggghts},
      {"stainless-steel-32.5um", Lubrication::davis, MinSeparation::max, ContactLaw::instantaneous, Damping::liggghts},
      {"chrome-steel-14um", Lubrication::davis, MinSeparation::glass_transition, ContactLaw::hertz, Damping::limited},
      {"alumina-smooth", Lubrication::davis, MinSeparation::glass_transition, ContactLaw::hertz, Damping::liggghts},
      {"alumina-44um", Lubrication::davis, MinSeparation::constant, ContactLaw::hertz, Damping::limited},
      {"alumina-57um", Lubrication::reynolds, MinSeparation::max, ContactLaw::instantaneous, Damping::liggghts},
  };
  const double tolerances[] = {1e-6, 1e-8, 1e-10, 1e-11, 1e-12, 1e-13};
  std::printf("| rtol | max abs(de), all combinations (where) | mean steps per collision |\n|---|---|---|\n");
  for (double rtol : tolerances) {
    double worst = 0.0, steps = 0.0, worst_St = 0.0;
    const char* worst_case = "";
    int n = 0;
    for (const Combination& k : combinations) {
      Case c = preset(k.preset);
      c.model.lubrication = k.law;
      c.model.min_separation = k.crit;
      c.model.contact = k.contact;
      c.model.damping = k.damping;
      c.solver.rtol = rtol;
      for (int i = 0; i < 24; ++i) {
        const double v0 = impact_speed(c, 0.3 * std::pow(100.0 / 0.3, i / 23.0));
        const Outcome ref = solve_reference(c, v0);
        const double de = std::abs(ref.e - solve_closed_form(c, v0).e);
        if (de > worst) {
          worst = de;
          worst_St = ref.St;
          worst_case = k.preset;
        }
        steps += static_cast<double>(ref.stats.steps);
        ++n;
      }
    }
    std::printf("| %.0e | %.2e (%s, St %.3g) | %.0f |\n", rtol, worst, worst_case, worst_St, steps / n);
  }
  return 0;
}
