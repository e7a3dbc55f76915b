#include "validation/liggghts_export.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <fmt/format.h>

#include "dem/dem.hpp"
#include "pendular/errors.hpp"
#include "pendular/version.hpp"

namespace pendular::validation {

std::optional<std::string> liggghts_unsupported(const Case& c) {
  const Model& m = c.model;
  if (m.lubrication != Lubrication::washino && m.lubrication != Lubrication::none) {
    return fmt::format(
        "model.lubrication = {}: LIGGGHTS 3.x has no such law; allowed: washino (its cohesion "
        "washino/capillary/viscous) or none (a dry collision)",
        to_string(m.lubrication));
  }
  if (m.lubrication == Lubrication::washino && m.min_separation != MinSeparation::constant) {
    return fmt::format(
        "model.min_separation = {}: LIGGGHTS' washino law cuts the film off at a constant gap "
        "(minSeparationDistanceRatio); allowed: constant (--set model.min_separation=constant, h_min = "
        "model.roughness)",
        to_string(m.min_separation));
  }
  if (m.contact != ContactLaw::hertz) {
    return fmt::format("model.contact = {}: the export writes LIGGGHTS' Hertz model; allowed: hertz",
                       to_string(m.contact));
  }
  if (m.damping != Damping::liggghts) {
    return fmt::format("model.damping = {}: LIGGGHTS' Hertz model damps as LIGGGHTS does; allowed: liggghts",
                       to_string(m.damping));
  }
  if (m.effects.any()) return "[model.effects]: LIGGGHTS has none of these effects; switch them off (all 0)";
  return std::nullopt;
}

std::string liggghts_input(const Case& c, double v0) {
  if (const auto why = liggghts_unsupported(c)) throw InputError(*why);
  const DemSettings& s = c.solver.dem;
  const double r1 = c.striker.radius, r2 = c.target.radius, h0 = c.liquid.film_thickness;
  const double start_gap = dem_start_gap(c, v0);
  // the DEM's step count: from its start time (film contact at t = 0) to its end time
  const double t0 = -(start_gap - h0) / v0;
  const auto steps = static_cast<long>(std::ceil((s.t_end - t0) / s.dt));
  const long chunks = steps / s.stride, rest = steps % s.stride;
  const double reach = std::max(r1, r2);
  const double travel = v0 * (s.t_end - t0);  // neither sphere moves farther
  const double lo = -(4.0 * reach + travel), hi = r1 + r2 + start_gap + 4.0 * reach + travel;
  const double skin = std::max(0.1 * reach, 2.0 * h0);

  std::string wet;
  if (c.model.lubrication == Lubrication::washino) {
    // washino's bridge exists while dist < distMax = 0.1 cbrt(volBond1000), volBond1000 =
    // 0.05 (volLi1000 + volLj1000) and volL1000 = 1333.333333 pi r^3 content: the content that
    // makes distMax = h0. minSeparationDistanceRatio is a ratio to the reduced radius.
    const double content =
        std::pow(10.0 * h0, 3) / (0.05 * 1333.333333 * std::numbers::pi * (std::pow(r1, 3) + std::pow(r2, 3)));
    const double reduced = r1 * r2 / (r1 + r2);
    wet = fmt::format(
        "fix m5 all property/global surfaceLiquidContentInitial scalar {:.17g}\n"
        "fix m6 all property/global surfaceTension scalar 0.0\n"
        "fix m7 all property/global fluidViscosity scalar {:.17g}\n"
        "fix m8 all property/global contactAngle peratomtype 0.0 0.0\n"
        "fix m9 all property/global minSeparationDistanceRatio scalar {:.17g}\n"
        "fix m10 all property/global maxSeparationDistanceRatio scalar 1.1\n"
        "pair_style gran model hertz tangential no_history cohesion washino/capillary/viscous\n",
        content, c.liquid.viscosity, c.model.roughness / reduced);
  } else {
    wet = "pair_style gran model hertz tangential no_history\n";
  }

  std::string in;
  in += fmt::format(
      "# LIGGGHTS 3.x input written by pendular {} ({}): `pendular export liggghts` for case {}\n"
      "# v0 = {:.17g} m/s (St = {:.10g}), dt = {:.17g} s, output stride {} steps, end time {:.17g} s after film\n"
      "# contact; lubrication {}, h0 = {:.17g} m{}. Its result is the line\n"
      "#   pendular-result e=<value> outcome=<rebound|agglomerated>\n"
      "# to compare with `pendular collide --solver dem --scheme plain` on the same case.\n",
      build::version, build::git_revision, c.name, v0, stokes_number(c, v0), s.dt, s.stride, s.t_end,
      to_string(c.model.lubrication), h0,
      c.model.lubrication == Lubrication::washino ? fmt::format(", h_min = {:.17g} m", c.model.roughness) : "");
  in += fmt::format(
      "atom_style granular\n"
      "atom_modify map array\n"
      "boundary f f f\n"
      "newton off\n"
      "communicate single vel yes\n"
      "units si\n"
      "region domain block {0:.17g} {1:.17g} {2:.17g} {3:.17g} {2:.17g} {3:.17g} units box\n"
      "create_box 2 domain\n"
      "neighbor {4:.17g} bin\n"
      "neigh_modify delay 0\n"
      "hard_particles yes\n",
      lo, hi, -4.0 * reach, 4.0 * reach, skin);
  in += fmt::format(
      "fix m1 all property/global youngsModulus peratomtype {0:.17g} {1:.17g}\n"
      "fix m2 all property/global poissonsRatio peratomtype {2:.17g} {3:.17g}\n"
      "fix m3 all property/global coefficientRestitution peratomtypepair 2 {4:.17g} {4:.17g} {4:.17g} {4:.17g}\n"
      "fix m4 all property/global coefficientFriction peratomtypepair 2 0.0 0.0 0.0 0.0\n",
      c.striker.youngs_modulus, c.target.youngs_modulus, c.striker.poisson_ratio, c.target.poisson_ratio,
      c.restitution_dry);
  in += wet + "pair_coeff * *\n";
  in += fmt::format(
      "timestep {:.17g}\n"
      "fix integr all nve/sphere\n"
      "create_atoms 1 single 0.0 0.0 0.0 units box\n"
      "create_atoms 2 single {:.17g} 0.0 0.0 units box\n"
      "set atom 1 diameter {:.17g} density {:.17g} vx {:.17g}\n"
      "set atom 2 diameter {:.17g} density {:.17g}\n",
      s.dt, r1 + r2 + start_gap, 2.0 * r1, c.striker.density, v0, 2.0 * r2, c.target.density);
  in += fmt::format(
      "variable gap equal x[2]-x[1]-{0:.17g}\n"
      "variable e equal (vx[2]-vx[1])/{1:.17g}\n"
      "thermo_modify format float %20.16g\n"
      "thermo {2}\n"
      "# pendular's paper read-out: every {2} steps, separated once the spheres move apart with the gap\n"
      "# back at h0 (the film acted: nothing else turns the approach round; the bridge and every force\n"
      "# are gone there); else agglomerated at the end time\n"
      "run 0\n"
      "variable chunk loop {3}\n"
      "label next_output\n"
      "run {2} pre no post no\n"
      "if \"${{gap}} >= {4:.17g} && ${{e}} > 0\" then \"jump SELF separated\"\n"
      "next chunk\n"
      "jump SELF next_output\n",
      r1 + r2, v0, s.stride, chunks, h0);
  if (rest > 0) {
    in += fmt::format("run {} pre no post no\n", rest);
    in += fmt::format("if \"${{gap}} >= {:.17g} && ${{e}} > 0\" then \"jump SELF separated\"\n", h0);
  }
  in +=
      "print \"pendular-result e=${e} outcome=agglomerated\"\n"
      "jump SELF finished\n"
      "label separated\n"
      "print \"pendular-result e=${e} outcome=rebound\"\n"
      "label finished\n";
  return in;
}

}  // namespace pendular::validation
