#include "sph/collision_plan.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <numbers>
#include <thread>

#include <sys/resource.h>
#include <unistd.h>

#include <fmt/format.h>

#include "src/case_io.hpp"
#include "pendular/errors.hpp"
#include "src/resources.hpp"
#include "src/toml_text.hpp"

namespace pendular::sph {
namespace {

SphereMotion parse_motion(const std::string& text) {
  if (text == "free") return SphereMotion::free;
  if (text == "prescribed") return SphereMotion::prescribed;
  throw InputError("sph.motion = \"" + text + "\" is not allowed; allowed: free, prescribed");
}

SphStage parse_stage(const std::string& text) {
  if (text == "collision") return SphStage::collision;
  if (text == "approach") return SphStage::approach;
  throw InputError("sph.stage = \"" + text + "\" is not allowed; allowed: collision, approach");
}

FilmStart parse_start(const std::string& text) {
  if (text == "lubrication") return FilmStart::lubrication;
  if (text == "rest") return FilmStart::rest;
  throw InputError("sph.start = \"" + text + "\" is not allowed; allowed: lubrication, rest");
}

Alignment parse_alignment(const std::string& text) {
  if (text == "central") return Alignment::central;
  if (text == "interlocking") return Alignment::interlocking;
  throw InputError("sph.alignment = \"" + text + "\" is not allowed; allowed: central, interlocking");
}

ThinFilm parse_thin_film(const std::string& text) {
  if (text == "keep") return ThinFilm::keep;
  if (text == "remove") return ThinFilm::remove;
  throw InputError("sph.thin_film = \"" + text + "\" is not allowed; allowed: keep, remove");
}

MassScaling parse_mass_scaling(const std::string& text) {
  if (text == "stiffness") return MassScaling::stiffness;
  if (text == "sound-speed") return MassScaling::sound_speed;
  throw InputError("sph.mass_scaling = \"" + text + "\" is not allowed; allowed: stiffness, sound-speed");
}

double number_of(const toml::node& node, const std::string& field, const std::string& range) {
  if (auto v = node.value<double>()) return *v;
  throw InputError(fmt::format("{} = {} is not a number; allowed: {}", field, toml_text(node), range));
}

void require(bool ok, const std::string& field, double value, const std::string& range) {
  if (!ok) throw InputError(fmt::format("{} = {} is out of range; allowed: {}", field, value, range));
}

}  // namespace

FilmGeometry parse_geometry(const std::string& text) {
  if (text == "sphere-sphere") return FilmGeometry::sphere_sphere;
  if (text == "sphere-plane") return FilmGeometry::sphere_plane;
  if (text == "rough-plane-3d") return FilmGeometry::rough_plane_3d;
  if (text == "rough-spheres-3d") return FilmGeometry::rough_spheres_3d;
  throw InputError("sph.geometry = \"" + text +
                   "\" is not allowed; allowed: sphere-sphere, sphere-plane, rough-plane-3d, rough-spheres-3d");
}

std::string_view to_string(FilmGeometry g) {
  switch (g) {
    case FilmGeometry::sphere_sphere: return "sphere-sphere";
    case FilmGeometry::sphere_plane: return "sphere-plane";
    case FilmGeometry::rough_plane_3d: return "rough-plane-3d";
    case FilmGeometry::rough_spheres_3d: return "rough-spheres-3d";
  }
  return "unknown";
}

std::string_view to_string(SphereMotion m) { return m == SphereMotion::free ? "free" : "prescribed"; }
std::string_view to_string(SphStage s) { return s == SphStage::collision ? "collision" : "approach"; }
std::string_view to_string(FilmStart s) { return s == FilmStart::lubrication ? "lubrication" : "rest"; }
std::string_view to_string(ThinFilm t) { return t == ThinFilm::keep ? "keep" : "remove"; }
std::string_view to_string(MassScaling m) { return m == MassScaling::stiffness ? "stiffness" : "sound-speed"; }
std::string_view to_string(Alignment a) { return a == Alignment::central ? "central" : "interlocking"; }

void apply_sph_key(SphSettings& s, const std::string& key, const toml::node& node) {
  const std::string field = "sph." + key;
  auto text = [&](const char* allowed) {
    if (auto v = node.value<std::string>()) return *v;
    throw InputError(fmt::format("{} = {} is not a string; allowed: {}", field, toml_text(node), allowed));
  };
  auto number = [&](const char* range) { return number_of(node, field, range); };
  if (key == "stage")
    s.stage = parse_stage(text("collision, approach"));
  else if (key == "start")
    s.start = parse_start(text("lubrication, rest"));
  else if (key == "alignment")
    s.alignment = parse_alignment(text("central, interlocking"));
  else if (key == "thin_film")
    s.thin_film = parse_thin_film(text("keep, remove"));
  else if (key == "mass_scaling")
    s.mass_scaling = parse_mass_scaling(text("stiffness, sound-speed"));
  else if (key == "thin_film_gap")
    s.thin_film_gap = number("0 < thin_film_gap <= 2 [spacings]");
  else if (key == "cavitation_pressure")
    s.cavitation_pressure = number("-1e9 <= cavitation_pressure <= 0 [Pa gauge]");
  else if (key == "parting_floor")
    s.parting_floor = number("0.001 <= parting_floor <= 0.1 [v0]");
  else if (key == "threads") {
    const double n = number("an integer, 0 (automatic) to 1024");
    require(n >= 0.0 && n <= 1024.0 && n == std::floor(n), field, n, "an integer, 0 (automatic) to 1024");
    s.threads = static_cast<int>(n);
  } else if (key == "max_particles")
    s.max_particles = number("1e3 <= max_particles <= 1e9");
  else if (key == "geometry")
    s.geometry = parse_geometry(text("sphere-sphere, sphere-plane, rough-plane-3d, rough-spheres-3d"));
  else if (key == "motion")
    s.motion = parse_motion(text("free, prescribed"));
  else if (key == "spacing")
    s.spacing = number("0 < spacing <= a third of the gap [m]");
  else if (key == "c0_factor")
    s.c0_factor = number(">= 100");
  else if (key == "h_ratio")
    s.h_ratio = number("1 <= h_ratio <= 2.5");
  else if (key == "delta")
    s.delta = number("0 <= delta <= 1");
  else if (key == "cfl")
    s.cfl = number("0 < cfl <= 0.3");
  else if (key == "viscous_factor")
    s.viscous_factor = number("0 < viscous_factor <= 0.09");
  else if (key == "density_scale")
    s.density_scale = number("> 0");
  else if (key == "domain_radius")
    s.domain_radius = number("4 spacings < domain_radius < radius / 2 [m]");
  else if (key == "end_time")
    s.end_time = number("> 0 s");
  else if (key == "stop_gap")
    s.stop_gap = number(">= 1 spacing, below the starting gap");
  else if (key == "output_interval")
    s.output_interval = number(">= end_time / 1000 [s]");
  else if (key == "asperity_radius")
    s.asperity_radius = number(">= 0 m");
  else if (key == "asperity_pitch")
    s.asperity_pitch = number(">= 2 asperity_radius [m]");
  else if (key == "ring_radius")
    s.ring_radius = number(">= 0 m, below the gap");
  else if (key == "ring_pitch")
    s.ring_pitch = number(">= 2 ring_radius [m]");
  else {
    throw InputError(fmt::format(
        "{} is not a known key; allowed: stage, geometry, motion, spacing, c0_factor, h_ratio, "
        "delta, cfl, viscous_factor, density_scale, mass_scaling, domain_radius, end_time, stop_gap, output_interval, "
        "asperity_radius, asperity_pitch, alignment, ring_radius, ring_pitch, start, thin_film, "
        "thin_film_gap, "
        "cavitation_pressure, parting_floor, threads, max_particles",
        field));
  }
}

SphSettings read_sph_settings(const std::string& case_file, const std::vector<std::string>& sets,
                              std::vector<std::string>& case_sets) {
  SphSettings settings;
  const toml::table file = read_toml_file(case_file, "case file");
  if (const toml::table* t = file["sph"].as_table()) {
    for (const auto& [k, node] : *t) apply_sph_key(settings, std::string(k.str()), node);
  }
  for (const std::string& s : sets) {
    if (s.rfind("sph.", 0) != 0) {
      case_sets.push_back(s);
      continue;
    }
    const Assignment a = parse_assignment(s);
    apply_sph_key(settings, a.key, *a.value.get(a.key));
  }
  return settings;
}

namespace {

/// The rough pair's own checks and its spec (run.spec holds the shared sizes already).
void plan_rough_pair(SphRun& run, const SphSettings& s) {
  const double dx = run.spec.numerics.spacing, gap = run.spec.gap, Rd = run.spec.domain_radius;
  const Alignment alignment = s.alignment.value_or(Alignment::central);
  // three quarters of a spacing at least, or the lattice holds hardly a point of an asperity; the
  // tips apart at the start
  require(std::isfinite(s.asperity_radius) && s.asperity_radius >= 0.75 * dx && s.asperity_radius < gap,
          "sph.asperity_radius", s.asperity_radius,
          fmt::format("{} <= asperity_radius < {} m (0.75 spacings to half the surface gap)", 0.75 * dx, gap));
  // interlocking: the grids' asperities are p / sqrt 2 apart across the axis; closer than 2 r_m
  // they would touch flank on flank, which the head-on contact of the pair cannot represent
  const double min_pitch = (alignment == Alignment::interlocking ? 2.0 * std::numbers::sqrt2 : 2.0) * s.asperity_radius;
  require(std::isfinite(s.asperity_pitch) && s.asperity_pitch >= min_pitch && s.asperity_pitch < Rd,
          "sph.asperity_pitch", s.asperity_pitch,
          fmt::format("{} <= asperity_pitch < domain_radius ({} m){}", min_pitch, Rd,
                      alignment == Alignment::interlocking ? " (interlocking: 2 sqrt 2 asperity_radius, or the "
                                                             "grids' asperities touch flank on flank)"
                                                           : ""));
  run.settings.alignment = alignment;
  run.pair3 = RoughPairSpec{
      run.spec.fluid, run.spec.numerics, run.spec.radius,  gap,       Rd,
      run.v0,         s.asperity_radius, s.asperity_pitch, alignment, run.spec.mass > 0.0 ? 0.25 * run.spec.mass : 0.0};
}

}  // namespace

SphRun plan(const Case& c, double v0, const SphSettings& s) {
  SphRun run{c,
             v0,
             s,
             {},
             {},
             {},
             s.geometry == FilmGeometry::rough_plane_3d || s.geometry == FilmGeometry::rough_spheres_3d,
             s.geometry == FilmGeometry::sphere_sphere || s.geometry == FilmGeometry::rough_spheres_3d,
             0.0,
             0.0,
             0.0,
             0.0,
             0.0,
             1,
             {}};
  if (run.sphere_sphere && (c.striker.radius != c.target.radius || c.striker.density != c.target.density)) {
    throw InputError(
        fmt::format("sph.geometry = \"sphere-sphere\" needs equal spheres (mid-plane symmetry); "
                    "target.radius = {} and target.density = {} differ from the striker's",
                    c.target.radius, c.target.density));
  }
  const double R = c.striker.radius, H0 = c.liquid.film_thickness;
  const double gap = run.sphere_sphere ? 0.5 * H0 : H0;  // sphere to plane or mid-plane
  const double r_star = run.sphere_sphere ? 0.5 * R : R;
  const double dx = s.spacing.value_or(H0 / 16.0);
  require(std::isfinite(dx) && dx > 0.0 && dx <= gap / 3.0 * (1.0 + 1e-12), "sph.spacing", dx,
          fmt::format("0 < spacing <= {} m (three particles across the gap to resolve)", gap / 3.0));
  // the thin film's radial flow reaches ~100 v0 (r V / 2h at the domain's edge and a gap of a few um),
  // so the fluid is weakly compressible only above that; at 10 and 30 v0 the seed pair's collision
  // diverged (20 um), from 150 v0 to 1200 v0 e is the same to 0.002 (15 um)
  require(std::isfinite(s.c0_factor) && s.c0_factor >= 100.0, "sph.c0_factor", s.c0_factor,
          ">= 100 (C0 must exceed the film's flow speed, ~100 v0 in the thin gap)");
  require(s.h_ratio >= 1.0 && s.h_ratio <= 2.5, "sph.h_ratio", s.h_ratio, "1 <= h_ratio <= 2.5");
  // beyond 0.3 the ladder's squeeze film (rung 5) no longer gives the same force (docs/sph.md)
  require(s.cfl > 0.0 && s.cfl <= 0.3, "sph.cfl", s.cfl, "0 < cfl <= 0.3");
  // 0.125 h^2/nu bounds the plain Morris operator; beside walls whose no-slip velocity is extrapolated
  // (up to 4x) the seed pair at 20 um, k = 1, gave the same e to 2e-6 at 0.03, 0.06, 0.09, and leaked
  // at 0.10, erred by -0.003 at 0.11, by +0.016 at 0.125 (docs/sph.md)
  require(s.viscous_factor > 0.0 && s.viscous_factor <= 0.09, "sph.viscous_factor", s.viscous_factor,
          "0 < viscous_factor <= 0.09");
  require(s.delta >= 0.0 && s.delta <= 1.0, "sph.delta", s.delta, "0 <= delta <= 1");
  require(std::isfinite(s.density_scale) && s.density_scale > 0.0, "sph.density_scale", s.density_scale, "> 0");
  // the sound speed the fluid is given: mass scaling at the film's stiffness divides C0 by sqrt(k),
  // and the flow in the thin gap must stay below it as it must below C0 (above)
  const double sound_factor =
      s.mass_scaling == MassScaling::stiffness ? s.c0_factor / std::sqrt(s.density_scale) : s.c0_factor;
  require(sound_factor >= 100.0 * (1.0 - 1e-12), "sph.density_scale", s.density_scale,
          fmt::format("0 < density_scale <= (c0_factor / 100)^2 = {} (with mass_scaling = \"stiffness\" the sound "
                      "speed is c0_factor / sqrt(k) = {:.4g} v0 and must stay >= 100 v0; or raise sph.c0_factor)",
                      s.c0_factor * s.c0_factor / 1e4, sound_factor));
  const bool collision = s.stage == SphStage::collision;
  if (!collision && run.rough_pair()) {
    throw InputError(
        "sph.stage = \"approach\" is not offered for geometry = \"rough-spheres-3d\" (a whole collision of the "
        "pair); allowed: collision, or geometry = \"rough-plane-3d\" for the approach over a rough plane");
  }
  require(collision || (std::isfinite(s.stop_gap) && s.stop_gap >= 1.0 && s.stop_gap * dx < gap), "sph.stop_gap",
          s.stop_gap, fmt::format("1 <= stop_gap < {} (the starting gap in spacings)", gap / dx));
  require(std::isfinite(s.thin_film_gap) && s.thin_film_gap > 0.0 && s.thin_film_gap <= 2.0, "sph.thin_film_gap",
          s.thin_film_gap, "0 < thin_film_gap <= 2 [spacings]");
  require(std::isfinite(s.cavitation_pressure) && s.cavitation_pressure >= -1e9 && s.cavitation_pressure <= 0.0,
          "sph.cavitation_pressure", s.cavitation_pressure,
          "-1e9 <= cavitation_pressure <= 0 [Pa gauge] (-101325: the vapour pressure ~ vacuum)");
  require(std::isfinite(s.parting_floor) && s.parting_floor >= 1e-3 && s.parting_floor <= 0.1, "sph.parting_floor",
          s.parting_floor, "0.001 <= parting_floor <= 0.1 [v0] (0.001: the arrest speed)");
  require(std::isfinite(s.max_particles) && s.max_particles >= 1e3 && s.max_particles <= 1e9, "sph.max_particles",
          s.max_particles, "1e3 <= max_particles <= 1e9");
  if (collision && s.motion == SphereMotion::prescribed) {
    throw InputError(
        "sph.motion = \"prescribed\" needs sph.stage = \"approach\": a sphere at a prescribed speed cannot "
        "collide and rebound (allowed with stage = \"collision\": free)");
  }
  if (collision && !run.sphere_sphere) {
    throw InputError(fmt::format(
        "sph.geometry = \"{}\" runs the approach stage only (the collision is the case's pair: its contact law, "
        "reduced mass and read-out); allowed with stage = \"collision\": sphere-sphere, rough-spheres-3d",
        to_string(s.geometry)));
  }
  if (s.alignment && !run.rough_pair()) {
    throw InputError(
        fmt::format("sph.alignment = \"{}\" needs geometry = \"rough-spheres-3d\"", to_string(*s.alignment)));
  }

  if (collision && c.model.effects.any()) {
    throw InputError(
        "[model.effects]: the SPH film resolves the liquid itself and models none of the effects; "
        "switch them off for pendular sph");
  }
  const double Rd = s.domain_radius.value_or(c.model.domain_radius.value_or(std::sqrt(2.0 * r_star * H0)));
  require(std::isfinite(Rd) && Rd > 4.0 * dx && Rd < 0.5 * R, "sph.domain_radius", Rd,
          fmt::format("{} < domain_radius < {} m (four spacings to half the sphere radius)", 4.0 * dx, 0.5 * R));
  const bool rings = s.ring_radius != 0.0 || s.ring_pitch != 0.0;
  if (rings) {
    require(s.geometry == FilmGeometry::sphere_sphere, "sph.ring_radius", s.ring_radius,
            "0 unless geometry = \"sphere-sphere\"");
    require(std::isfinite(s.ring_radius) && s.ring_radius >= 2.0 * dx && s.ring_radius < 0.5 * gap, "sph.ring_radius",
            s.ring_radius, fmt::format("{} <= ring_radius < {} m (two spacings to half the gap)", 2.0 * dx, 0.5 * gap));
    require(std::isfinite(s.ring_pitch) && s.ring_pitch >= 2.0 * s.ring_radius && s.ring_pitch < 0.5 * Rd,
            "sph.ring_pitch", s.ring_pitch,
            fmt::format("{} <= ring_pitch < {} m (2 ring_radius to half the domain radius)", 2.0 * s.ring_radius,
                        0.5 * Rd));
  }
  const bool rough = run.spatial || rings;
  const FilmStart start = s.start.value_or(rough ? FilmStart::rest : FilmStart::lubrication);
  if (start == FilmStart::lubrication && rough) {
    throw InputError(
        "sph.start = \"lubrication\" has no film solution over asperities or rings; allowed with roughness: rest");
  }
  const double crossing = gap / (run.sphere_sphere ? 0.5 * v0 : v0);
  run.end_time = s.end_time.value_or((collision ? 20.0 : 10.0) * crossing);
  require(std::isfinite(run.end_time) && run.end_time > 0.0, "sph.end_time", run.end_time, "> 0 s");
  run.output_interval = s.output_interval.value_or(std::max(crossing / 40.0, run.end_time / 1000.0));
  require(std::isfinite(run.output_interval) && run.output_interval >= run.end_time / 1000.0, "sph.output_interval",
          run.output_interval,
          fmt::format(">= end_time / 1000 = {} s (at most 1000 snapshots)", run.end_time / 1000.0));
  run.stop_gap = s.stop_gap * dx;
  run.spec.fluid = {c.liquid.density * s.density_scale, c.liquid.viscosity, sound_factor * v0};
  run.spec.numerics.spacing = dx;
  run.spec.numerics.h_ratio = s.h_ratio;
  run.spec.numerics.cfl = s.cfl;
  run.spec.numerics.viscous_factor = s.viscous_factor;
  run.spec.numerics.delta = s.delta;
  run.spec.radius = R;
  run.spec.gap = gap;
  run.spec.domain_radius = Rd;
  run.spec.speed = run.sphere_sphere ? 0.5 * v0 : v0;
  run.spec.mass = s.motion == SphereMotion::free ? mass(c.striker) : 0.0;
  run.spec.sphere_sphere = run.sphere_sphere;
  run.spec.lubrication_start = start == FilmStart::lubrication;
  run.spec.ring_radius = rings ? s.ring_radius : 0.0;
  run.spec.ring_pitch = rings ? s.ring_pitch : 0.0;
  run.settings.start = start;
  run.spec.numerics.pressure_floor = s.cavitation_pressure;
  if (!run.spatial && (s.asperity_radius != 0.0 || s.asperity_pitch != 0.0)) {
    throw InputError(
        fmt::format("sph.asperity_radius = {}, sph.asperity_pitch = {}: asperities need "
                    "geometry = \"rough-plane-3d\" or \"rough-spheres-3d\" (r-z cannot hold them)",
                    s.asperity_radius, s.asperity_pitch));
  }
  if (run.rough_pair()) plan_rough_pair(run, s);
  if (s.geometry == FilmGeometry::rough_plane_3d) {
    require(std::isfinite(s.asperity_radius) && s.asperity_radius >= 0.0 && s.asperity_radius < gap,
            "sph.asperity_radius", s.asperity_radius, fmt::format("0 <= asperity_radius < the gap ({} m)", gap));
    if (s.asperity_radius > 0.0) {
      require(std::isfinite(s.asperity_pitch) && s.asperity_pitch >= 2.0 * s.asperity_radius && s.asperity_pitch < Rd,
              "sph.asperity_pitch", s.asperity_pitch,
              fmt::format("{} <= asperity_pitch < domain_radius ({} m)", 2.0 * s.asperity_radius, Rd));
    }
    run.spec3 = RoughSphereSpec{run.spec.fluid,
                                run.spec.numerics,
                                R,
                                gap,
                                Rd,
                                v0,
                                s.asperity_radius,
                                s.asperity_radius > 0.0 ? s.asperity_pitch : 0.0,
                                s.motion == SphereMotion::free ? 0.25 * mass(c.striker) : 0.0};
  }
  const ResourceEstimate need = estimate_resources(run);
  run.particles = need.particles;
  run.memory = need.memory;
  if (need.particles > s.max_particles) {
    throw InputError(fmt::format(
        "sph.spacing = {} m, sph.domain_radius = {} m: about {:.3g} particles, above sph.max_particles = {:.3g} "
        "(raise sph.max_particles to run it anyway; it needs about {:.3g} GB)",
        dx, Rd, need.particles, s.max_particles, need.memory / 1e9));
  }
  const double usable = usable_memory();
  if (need.memory > 0.8 * usable) {
    throw InputError(
        fmt::format("sph.spacing = {} m, sph.domain_radius = {} m: about {:.3g} particles need about {:.3g} GB, "
                    "above 80 % of the {:.3g} GB this process may use; allowed: a coarser spacing or a smaller domain",
                    dx, Rd, need.particles, need.memory / 1e9, usable / 1e9));
  }
  run.threads = choose_threads(s.threads, need.particles);
  return run;
}

ResourceEstimate estimate_resources(const SphRun& run) {
  const SphereGapSpec& g = run.spec;
  const double dx = g.numerics.spacing, R = g.radius, Rd = g.domain_radius;
  const double layers = wall_layers(g.numerics);
  auto local_gap = [&](double r) { return g.gap + R - std::sqrt(R * R - r * r); };
  constexpr int n = 512;  // midpoint rule over the domain's radius
  double area = 0.0, volume = 0.0;
  for (int k = 0; k < n; ++k) {
    const double r = (k + 0.5) * Rd / n;
    area += local_gap(r) * Rd / n;
    volume += local_gap(r) * 0.5 * std::numbers::pi * r * Rd / n;  // a quarter of the ring
  }
  if (run.rough_pair()) {  // the half gap's volume per side, the walls of one or both spheres
    const double quarter_disk = 0.25 * std::numbers::pi * Rd * Rd;
    const double sides = run.pair3.alignment == Alignment::central ? 1.0 : 2.0;
    const double particles = sides * (volume / (dx * dx * dx) + layers * quarter_disk / (dx * dx));
    return {particles, particles * 6000.0};
  }
  if (run.spatial) {
    const double quarter_disk = 0.25 * std::numbers::pi * Rd * Rd;
    const double particles = volume / (dx * dx * dx) + 2.0 * layers * quarter_disk / (dx * dx);
    return {particles, particles * 6000.0};  // 3D: ~110 listed pairs per particle, ghosts on two mirrors
  }
  const double walls = (run.sphere_sphere ? 1.0 : 2.0) * layers * Rd / dx;
  const double particles = area / (dx * dx) + walls;
  return {particles, particles * 1500.0};  // r-z: ~30 listed pairs per particle and the per-point arrays
}

int choose_threads(int requested, double particles) {
  if (requested > 0) return requested;
  const int cores = std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  // below ~1000 particles a step is too short to share (983 particles, two threads: 1.09x)
  if (particles < 1000.0) return 1;
  double load = 0.0;
  if (getloadavg(&load, 1) != 1) load = 0.0;
  const int idle = cores - static_cast<int>(std::lround(load));
  return std::clamp(idle, 1, cores);
}

nlohmann::json settings_json(const SphRun& r) {
  return {{"geometry", std::string(to_string(r.settings.geometry))},
          {"motion", std::string(to_string(r.settings.motion))},
          {"spacing", r.spec.numerics.spacing},
          {"c0_factor", r.settings.c0_factor},
          {"c0", r.spec.fluid.sound_speed},
          {"h_ratio", r.spec.numerics.h_ratio},
          {"delta", r.spec.numerics.delta},
          {"cfl", r.spec.numerics.cfl},
          {"viscous_factor", r.spec.numerics.viscous_factor},
          {"density_scale", r.settings.density_scale},
          {"mass_scaling", std::string(to_string(r.settings.mass_scaling))},
          {"fluid_density", r.spec.fluid.density},
          {"domain_radius", r.spec.domain_radius},
          {"end_time", r.end_time},
          {"stop_gap", r.settings.stop_gap},
          {"output_interval", r.output_interval},
          {"asperity_radius", r.settings.asperity_radius},
          {"asperity_pitch", r.settings.asperity_pitch},
          {"alignment", r.rough_pair() ? nlohmann::json(std::string(to_string(r.pair3.alignment))) : nlohmann::json()},
          {"ring_radius", r.settings.ring_radius},
          {"ring_pitch", r.settings.ring_pitch},
          {"stage", std::string(to_string(r.settings.stage))},
          {"start", std::string(to_string(r.settings.start.value_or(FilmStart::rest)))},
          {"thin_film", std::string(to_string(r.settings.thin_film))},
          {"thin_film_gap", r.settings.thin_film_gap},
          {"cavitation_pressure", r.settings.cavitation_pressure},
          {"parting_floor", r.settings.parting_floor},
          {"threads", r.threads},
          {"openmp_wait_policy", std::getenv("OMP_WAIT_POLICY") ? std::getenv("OMP_WAIT_POLICY") : "unset (spinning)"},
          {"estimated_particles", r.particles},
          {"estimated_memory_bytes", r.memory},
          {"time_step", "min(cfl h/(c_max+|v|max), viscous_factor (2/D) h^2/nu, 0.25 sqrt(h/|a|max))"}};
}

}  // namespace pendular::sph
