#include "sph/flow_sections.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <numbers>

#include <fmt/format.h>

#include "sph/collision_walls.hpp"
#include "src/io/gnuplot.hpp"
#include "src/io/row_table.hpp"

namespace pendular::sph {
namespace {

/// One particle of a flow section.
struct FlowRow {
  double x, y, z, u_x, u_y, u_z, pressure, owner;
};

const io::RowSchema<FlowRow>& flow_schema() {
  static const io::RowSchema<FlowRow> schema = {
      {"x", "m", "position (plan: x; section: s = (x + y) / sqrt 2 along the diagonal)", &FlowRow::x},
      {"y", "m", "position (plan: y; section: the distance from the plane x = y)", &FlowRow::y},
      {"z", "m", "height above the mid-plane", &FlowRow::z},
      {"u_x", "m/s", "velocity (section: along s)", &FlowRow::u_x},
      {"u_y", "m/s", "velocity (section: across the plane)", &FlowRow::u_y},
      {"u_z", "m/s", "velocity", &FlowRow::u_z},
      {"pressure", "Pa", "gauge pressure (boundary particles: the wall's extrapolated pressure)", &FlowRow::pressure},
      {"owner", "-", "-1 fluid, 0 the upper sphere, 1 the lower sphere", &FlowRow::owner}};
  return schema;
}

/// How far the pictures reach from the axis: six asperity pitches (the contact and its channels).
double zoom(const SphRun& run) { return std::min(6.0 * run.pair3.asperity_pitch, run.spec.domain_radius); }

}  // namespace

FlowSections::FlowSections(const SphRun& run, std::filesystem::path folder) : run_(run), folder_(std::move(folder)) {
  if (!run.rough_pair()) return;
  const double h0 = run.c.liquid.film_thickness, reach = tip_reach(run);
  moments_ = {{reach + 0.5 * (h0 - reach), "halfway to contact"},
              {reach + 0.1 * (h0 - reach), "a tenth of the way from contact"},
              {reach, "solid contact"}};
}

void FlowSections::observe(const Solver<3>& s, double gap) {
  for (std::size_t k = 0; k < moments_.size(); ++k) {
    if (!moments_[k].written && gap <= moments_[k].gap) write(s, k);
  }
}

void FlowSections::write(const Solver<3>& s, std::size_t k) {
  const double dx = run_.spec.numerics.spacing, reach_xy = zoom(run_) + 2.0 * dx;
  const bool central = run_.pair3.alignment == Alignment::central;
  const double upper_surface = run_.spec.gap + s.body(0).displacement[2];
  const double lower_surface = central ? -upper_surface : -run_.spec.gap + s.body(1).displacement[2];
  const double plan_z =
      central ? upper_surface - 0.5 * run_.pair3.asperity_radius : 0.5 * (upper_surface + lower_surface);
  std::vector<FlowRow> plan, section;
  double fastest = 0.0;
  for (std::size_t i = 0; i < s.particle_count(); ++i) {
    const Vec<3>& x = s.position(i);
    if (x[0] > reach_xy || x[1] > reach_xy) continue;
    const Vec<3>& u = s.velocity(i);
    const double owner = s.owner(i);
    if (std::abs(x[2] - plan_z) < 0.6 * dx) {
      plan.push_back({x[0], x[1], x[2], u[0], u[1], u[2], s.pressure(i), owner});
      if (owner < 0) fastest = std::max(fastest, std::hypot(u[0], u[1]));
    }
    const double across = (x[0] - x[1]) / std::numbers::sqrt2;
    if (std::abs(across) < 0.75 * dx) {
      const double along = (x[0] + x[1]) / std::numbers::sqrt2, u_along = (u[0] + u[1]) / std::numbers::sqrt2;
      section.push_back(
          {along, across, x[2], u_along, (u[0] - u[1]) / std::numbers::sqrt2, u[2], s.pressure(i), owner});
    }
  }
  Moment& m = moments_[k];
  m.written = true;
  m.t = s.time();
  m.arrow_scale = fastest > 0.0 ? 1e6 * 1.5 * dx / fastest : 0.0;  // the fastest arrow 1.5 spacings long
  const nlohmann::json meta = {
      {"t", s.time()},    {"moment", m.label}, {"gap", pair_motion(run_, s.system().bodies).gap},
      {"plan_z", plan_z}, {"spacing", dx},     {"alignment", std::string(to_string(run_.pair3.alignment))}};
  io::write_table((folder_ / fmt::format("flow_{}_plan.csv", k)).string(), io::row_table(plan, flow_schema(), meta));
  io::write_table((folder_ / fmt::format("flow_{}_section.csv", k)).string(),
                  io::row_table(section, flow_schema(), meta));
}

void FlowSections::plot() const {
  std::vector<std::size_t> written;
  for (std::size_t k = 0; k < moments_.size(); ++k) {
    if (moments_[k].written) written.push_back(k);
  }
  if (written.empty()) return;
  const double z = 1e6 * zoom(run_);
  std::ofstream gp(folder_ / "sph_flow.gp");
  gp << "# The liquid between the asperities: plan (left) and diagonal section x = y (right) at the moments of\n"
        "# the approach; fluid coloured by pressure, arrows the in-plane velocity; walls grey. Written by pendular "
        "sph\n"
        "set datafile separator ','\nset datafile commentschars '#'\n"
     << fmt::format("set terminal pngcairo size 1500,{}\nset encoding utf8\nset output 'sph_flow.png'\n",
                    420 * written.size() + 40)
     << fmt::format("set multiplot layout {},2\n", written.size())
     << "set palette rgb 33,13,10\nset cblabel 'pressure [MPa]'\n";
  for (std::size_t k : written) {
    const Moment& m = moments_[k];
    const std::string plan = fmt::format("flow_{}_plan.csv", k), section = fmt::format("flow_{}_section.csv", k);
    gp << fmt::format(
        "set title {}\nset xlabel 'x [µm]'\nset ylabel 'y [µm]'\nset size ratio -1\n"
        "set xrange [0:{}]\nset yrange [0:{}]\n"
        "plot '{}' every ::1 using ($8 >= 0 ? $1*1e6 : 1/0):($2*1e6) with points pt 7 ps 0.6 lc rgb 'grey60' notitle, "
        "'' every ::1 using ($8 < 0 ? $1*1e6 : 1/0):($2*1e6):($7*1e-6) with points pt 7 ps 0.6 palette notitle, "
        "'' every ::1 using ($8 < 0 ? $1*1e6 : 1/0):($2*1e6):($4*{}):($5*{}) with vectors lc rgb 'black' notitle\n",
        io::gnuplot_quoted(fmt::format("plan, {}: t = {:.3f} ms, gap {:.1f} µm", m.label, 1e3 * m.t, 1e6 * m.gap)), z,
        z, plan, m.arrow_scale, m.arrow_scale);
    gp << fmt::format(
        "set title {}\nset xlabel 's = (x + y) / √2 [µm]'\nset ylabel 'z [µm]'\nset size noratio\n"
        "set xrange [0:{}]\nset yrange [*:*]\n"
        "plot '{}' every ::1 using ($8 >= 0 ? $1*1e6 : 1/0):($3*1e6) with points pt 7 ps 0.6 lc rgb 'grey60' notitle, "
        "'' every ::1 using ($8 < 0 ? $1*1e6 : 1/0):($3*1e6):($7*1e-6) with points pt 7 ps 0.6 palette notitle, "
        "'' every ::1 using ($8 < 0 ? $1*1e6 : 1/0):($3*1e6):($4*{}):($6*{}) with vectors lc rgb 'black' notitle\n",
        io::gnuplot_quoted(fmt::format("section x = y, {}", m.label)), z, section, m.arrow_scale, m.arrow_scale);
  }
  gp << "unset multiplot\n";
  gp.close();
  io::run_gnuplot(folder_, "sph_flow.gp");
}

}  // namespace pendular::sph
