#pragma once
/// The picture of the liquid between the asperities of the 3D rough pair: at three moments of
/// the approach (the surface gap halfway from h0 to the tips' contact, a tenth of the way, and at
/// the contact) the particles near two planes, written as flow_K_plan.csv and
/// flow_K_section.csv (position, velocity, pressure, owner) and drawn in sph_flow.png (fluid
/// coloured by pressure in MPa, velocity arrows, walls grey):
///  - the plan: within 0.6 dx of the horizontal plane through the middle of the asperity layer
///    (central: half an asperity radius below the upper sphere's surface; interlocking: midway
///    between the two surfaces, which cuts both grids' asperities once the surface gap is below
///    2 r_m), the channels between the asperities seen from above;
///  - the section: within 0.75 dx of the diagonal plane x = y (which holds asperities of both
///    grids in either alignment), the film seen from the side, s = (x + y) / sqrt 2.
#include <filesystem>
#include <string>
#include <vector>

#include "sph/collision_plan.hpp"
#include "sph/solver.hpp"

namespace pendular::sph {

class FlowSections {
 public:
  FlowSections(const SphRun& run, std::filesystem::path folder);
  /// Writes the sections of every moment the surface gap `gap` has now reached.
  void observe(const Solver<3>& s, double gap);
  /// sph_flow.png from the moments written (none: nothing).
  void plot() const;

 private:
  struct Moment {
    double gap;  ///< [m] the surface gap at which it is taken
    std::string label;
    bool written = false;
    double t = 0.0, arrow_scale = 0.0;  ///< [s]; [um per m/s] the arrows' length
  };
  void write(const Solver<3>& s, std::size_t k);
  const SphRun& run_;
  std::filesystem::path folder_;
  std::vector<Moment> moments_;
};

}  // namespace pendular::sph
