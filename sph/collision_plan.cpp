#include "sph/collision_plan.hpp"

#include <cmath>

#include <fmt/format.h>

#include "src/case_io.hpp"
#include "src/errors.hpp"
#include "src/toml_text.hpp"

namespace pendular::sph {
namespace {

FilmGeometry parse_geometry(const std::string& text) {
  if (text == "sphere-sphere") return FilmGeometry::sphere_sphere;
  if (text == "sphere-plane") return FilmGeometry::sphere_plane;
  if (text == "rough-plane-3d") return FilmGeometry::rough_plane_3d;
  throw InputError("sph.geometry = \"" + text +
                   "\" is not allowed; allowed: sphere-sphere, sphere-plane, rough-plane-3d");
}

SphereMotion parse_motion(const std::string& text) {
  if (text == "free") return SphereMotion::free;
  if (text == "prescribed") return SphereMotion::prescribed;
  throw InputError("sph.motion = \"" + text + "\" is not allowed; allowed: free, prescribed");
}

double number_of(const toml::node& node, const std::string& field, const std::string& range) {
  if (auto v = node.value<double>()) return *v;
  throw InputError(fmt::format("{} = {} is not a number; allowed: {}", field, toml_text(node), range));
}

void require(bool ok, const std::string& field, double value, const std::string& range) {
  if (!ok) throw InputError(fmt::format("{} = {} is out of range; allowed: {}", field, value, range));
}

}  // namespace

std::string_view to_string(FilmGeometry g) {
  switch (g) {
    case FilmGeometry::sphere_sphere: return "sphere-sphere";
    case FilmGeometry::sphere_plane: return "sphere-plane";
    case FilmGeometry::rough_plane_3d: return "rough-plane-3d";
  }
  return "unknown";
}

std::string_view to_string(SphereMotion m) { return m == SphereMotion::free ? "free" : "prescribed"; }

void apply_sph_key(SphSettings& s, const std::string& key, const toml::node& node) {
  const std::string field = "sph." + key;
  auto text = [&](const char* allowed) {
    if (auto v = node.value<std::string>()) return *v;
    throw InputError(fmt::format("{} = {} is not a string; allowed: {}", field, toml_text(node), allowed));
  };
  auto number = [&](const char* range) { return number_of(node, field, range); };
  if (key == "geometry")
    s.geometry = parse_geometry(text("sphere-sphere, sphere-plane, rough-plane-3d"));
  else if (key == "motion")
    s.motion = parse_motion(text("free, prescribed"));
  else if (key == "spacing")
    s.spacing = number("0 < spacing <= a quarter of the gap [m]");
  else if (key == "c0_factor")
    s.c0_factor = number(">= 10");
  else if (key == "h_ratio")
    s.h_ratio = number("1 <= h_ratio <= 2.5");
  else if (key == "delta")
    s.delta = number("0 <= delta <= 1");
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
  else {
    throw InputError(
        fmt::format("{} is not a known key; allowed: geometry, motion, spacing, c0_factor, h_ratio, "
                    "delta, density_scale, domain_radius, end_time, stop_gap, output_interval, "
                    "asperity_radius, asperity_pitch",
                    field));
  }
}

SphSettings read_sph_settings(const std::string& case_file, const std::vector<std::string>& sets,
                              std::vector<std::string>& case_sets) {
  SphSettings settings;
  toml::table file;
  try {
    file = toml::parse_file(case_file);
  } catch (const toml::parse_error& err) {
    throw InputError(fmt::format("case file {}: {} (line {})", case_file, err.description(), err.source().begin.line));
  }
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

SphRun plan(const Case& c, double v0, const SphSettings& s) {
  SphRun run{
      c,   v0,  s,  {}, {}, s.geometry == FilmGeometry::rough_plane_3d, s.geometry == FilmGeometry::sphere_sphere,
      0.0, 0.0, 0.0};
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
  require(std::isfinite(dx) && dx > 0.0 && dx <= gap / 4.0, "sph.spacing", dx,
          fmt::format("0 < spacing <= {} m (a quarter of the gap to resolve)", gap / 4.0));
  require(std::isfinite(s.c0_factor) && s.c0_factor >= 10.0, "sph.c0_factor", s.c0_factor, ">= 10");
  require(s.h_ratio >= 1.0 && s.h_ratio <= 2.5, "sph.h_ratio", s.h_ratio, "1 <= h_ratio <= 2.5");
  require(s.delta >= 0.0 && s.delta <= 1.0, "sph.delta", s.delta, "0 <= delta <= 1");
  require(std::isfinite(s.density_scale) && s.density_scale > 0.0, "sph.density_scale", s.density_scale, "> 0");
  require(std::isfinite(s.stop_gap) && s.stop_gap >= 1.0 && s.stop_gap * dx < gap, "sph.stop_gap", s.stop_gap,
          fmt::format("1 <= stop_gap < {} (the starting gap in spacings)", gap / dx));
  const double Rd = s.domain_radius.value_or(c.model.domain_radius.value_or(std::sqrt(2.0 * r_star * H0)));
  require(std::isfinite(Rd) && Rd > 4.0 * dx && Rd < 0.5 * R, "sph.domain_radius", Rd,
          fmt::format("{} < domain_radius < {} m (four spacings to half the sphere radius)", 4.0 * dx, 0.5 * R));
  const double crossing = gap / (run.sphere_sphere ? 0.5 * v0 : v0);
  run.end_time = s.end_time.value_or(10.0 * crossing);
  require(std::isfinite(run.end_time) && run.end_time > 0.0, "sph.end_time", run.end_time, "> 0 s");
  run.output_interval = s.output_interval.value_or(std::max(crossing / 40.0, run.end_time / 1000.0));
  require(std::isfinite(run.output_interval) && run.output_interval >= run.end_time / 1000.0, "sph.output_interval",
          run.output_interval,
          fmt::format(">= end_time / 1000 = {} s (at most 1000 snapshots)", run.end_time / 1000.0));
  run.stop_gap = s.stop_gap * dx;
  run.spec.fluid = {c.liquid.density * s.density_scale, c.liquid.viscosity, s.c0_factor * v0};
  run.spec.numerics.spacing = dx;
  run.spec.numerics.h_ratio = s.h_ratio;
  run.spec.numerics.delta = s.delta;
  run.spec.radius = R;
  run.spec.gap = gap;
  run.spec.domain_radius = Rd;
  run.spec.speed = run.sphere_sphere ? 0.5 * v0 : v0;
  run.spec.mass = s.motion == SphereMotion::free ? mass(c.striker) : 0.0;
  run.spec.sphere_sphere = run.sphere_sphere;
  if (!run.spatial && (s.asperity_radius != 0.0 || s.asperity_pitch != 0.0)) {
    throw InputError(
        fmt::format("sph.asperity_radius = {}, sph.asperity_pitch = {}: asperities need "
                    "geometry = \"rough-plane-3d\" (r-z cannot hold them)",
                    s.asperity_radius, s.asperity_pitch));
  }
  if (run.spatial) {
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
  return run;
}

nlohmann::json settings_json(const SphRun& r) {
  return {{"geometry", std::string(to_string(r.settings.geometry))},
          {"motion", std::string(to_string(r.settings.motion))},
          {"spacing", r.spec.numerics.spacing},
          {"c0_factor", r.settings.c0_factor},
          {"c0", r.spec.fluid.sound_speed},
          {"h_ratio", r.spec.numerics.h_ratio},
          {"delta", r.spec.numerics.delta},
          {"density_scale", r.settings.density_scale},
          {"fluid_density", r.spec.fluid.density},
          {"domain_radius", r.spec.domain_radius},
          {"end_time", r.end_time},
          {"stop_gap", r.settings.stop_gap},
          {"output_interval", r.output_interval},
          {"asperity_radius", r.settings.asperity_radius},
          {"asperity_pitch", r.settings.asperity_pitch},
          {"time_step", "min(cfl h/(c_max+|v|max), 0.125 h^2/nu, 0.25 sqrt(h/|a|max)), cfl 0.25"}};
}

}  // namespace pendular::sph
