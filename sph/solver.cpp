#include "sph/solver.hpp"

#include "sph/kernel.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include <Eigen/Dense>

namespace pendular::sph {

namespace {

/// The adjugate adj(M) = det(M) M^-1, finite for a singular M.
template <int D>
Eigen::Matrix<double, D, D> adjugate(const Eigen::Matrix<double, D, D>& M) {
  Eigen::Matrix<double, D, D> adj;
  if constexpr (D == 2) {
    adj << M(1, 1), -M(0, 1), -M(1, 0), M(0, 0);
  } else {
    const Eigen::Vector3d r0 = M.row(0).transpose(), r1 = M.row(1).transpose(), r2 = M.row(2).transpose();
    adj.col(0) = r1.cross(r2);
    adj.col(1) = r2.cross(r0);
    adj.col(2) = r0.cross(r1);
  }
  return adj;
}

/// Bonet-Lok inverse of the moment matrix, blended towards the identity where the matrix is
/// nearly singular (a particle with few neighbours): L = adj(M) / (det + max(a - det, 0)) +
/// (1 - w) I, w = det / (det + max(a - det, 0)), a = 0.1 (the regularisation of SPHinXsys's
/// kernel correction). Full support gives M ~ I, det ~ 1: the plain inverse.
template <int D>
Eigen::Matrix<double, D, D> regularised_inverse(const Eigen::Matrix<double, D, D>& M) {
  constexpr double a = 0.1;
  const double det = M.determinant();
  const double denominator = det + std::max(a - det, 0.0);
  if (!(denominator > 0.0)) return Eigen::Matrix<double, D, D>::Identity();
  const double w = det / denominator;
  if (det > 1e-6 * a) return w * M.inverse() + (1.0 - w) * Eigen::Matrix<double, D, D>::Identity();
  // nearly singular (a particle whose neighbours lie on a line or a plane): w M^-1 = adj(M) / denominator,
  // the same value without the overflow of M^-1 (0 x inf) as det -> 0
  return adjugate<D>(M) / denominator + (1.0 - w) * Eigen::Matrix<double, D, D>::Identity();
}

std::string fmt_time(const std::string& what, double t, long steps) {
  return what + " at t = " + std::to_string(t) + " s, step " + std::to_string(steps);
}

/// Minimum image along the periodic axes.
template <int D>
inline void minimum_image(Vec<D>& d, const std::vector<Periodic>& periodic) {
  for (const Periodic& pd : periodic) {
    const double L = pd.upper - pd.lower;
    if (d[pd.axis] > 0.5 * L)
      d[pd.axis] -= L;
    else if (d[pd.axis] < -0.5 * L)
      d[pd.axis] += L;
  }
}

/// The no-slip factor beta of a fluid-wall pair: u_a - u_b = beta (u_a - v_w) with
/// beta = 1 + d_b / d_a (Morris, Fox & Zhu 1997), d_a the distance of the fluid particle from the
/// wall's tangent plane at b, capped (a particle closing on the wall would make it unbounded).
template <int D>
double no_slip_factor(const Vec<D>& x_ab, const Vec<D>& normal_b, double depth_b, double cap) {
  const double d_a = x_ab.dot(normal_b) - depth_b;
  return d_a * (cap - 1.0) > depth_b ? 1.0 + depth_b / d_a : cap;
}

}  // namespace

template <int D>
Solver<D>::Solver(System<D> system) : s_(std::move(system)) {
  const Numerics& n = s_.numerics;
  auto require = [](bool ok, const std::string& what) {
    if (!ok) throw std::invalid_argument(what);
  };
  require(n.spacing > 0.0 && std::isfinite(n.spacing), "sph spacing must be > 0");
  require(n.h_ratio >= 1.0 && n.h_ratio <= 2.5, "sph h_ratio must be in [1, 2.5]");
  require(n.delta >= 0.0 && n.delta <= 1.0, "sph delta must be in [0, 1]");
  require(n.cfl > 0.0 && n.cfl <= 0.5, "sph cfl must be in (0, 0.5]");
  require(s_.fluid.density > 0.0 && s_.fluid.viscosity > 0.0 && s_.fluid.sound_speed > 0.0,
          "fluid density, viscosity and sound speed must be > 0");
  require(!(s_.geometry == Geometry::axisymmetric) || D == 2, "r-z geometry is two-dimensional");
  require(!(s_.geometry == Geometry::spatial) || D == 3, "spatial geometry is three-dimensional");
  for (const Mirror& m : s_.mirrors) require(m.axis >= 0 && m.axis < D, "mirror axis out of range");
  for (const Periodic& p : s_.periodic) {
    require(p.axis >= 0 && p.axis < D && p.upper > p.lower, "periodic axis or range invalid");
  }
  if (s_.axisymmetric()) {
    s_.mirrors.insert(s_.mirrors.begin(), Mirror{0, 0.0});
    for (const Vec<D>& p : s_.x) require(p[0] > 0.0, "r-z particles must lie at r > 0");
    for (RigidBody<D>& b : s_.bodies) b.free_axes[0] = 0.0;
  }
  require(s_.mirrors.size() <= 8 * sizeof(unsigned), "too many mirrors");
  for (int k : s_.body) require(k >= -1 && k < static_cast<int>(s_.bodies.size()), "particle of an unknown body");
  const std::size_t count = s_.x.size();
  require(s_.v.size() == count && s_.rho.size() == count && s_.mass.size() == count && s_.body.size() == count &&
              s_.normal.size() == count && s_.depth.size() == count,
          "particle arrays of different lengths");
  take_particles();
  require(nf_ > 0, "no fluid particles");
  for (std::size_t k = 0; k < s_.bodies.size(); ++k) {
    RigidBody<D>& b = s_.bodies[k];
    if (b.prescribed_velocity) b.velocity = b.prescribed_velocity(0.0);
  }
  for (std::size_t i = nf_; i < n_real_; ++i) u_[i] = s_.bodies[kind_[i]].velocity;
  body_acc_.assign(s_.bodies.size(), Vec<D>::Zero());
  build_neighbours();
  evaluate(0.0);
  choose_time_step();
}

template <int D>
void Solver<D>::take_particles() {
  std::vector<std::size_t> order(s_.x.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_partition(order.begin(), order.end(), [&](std::size_t i) { return s_.body[i] < 0; });
  n_real_ = order.size();
  nf_ = static_cast<std::size_t>(std::count(s_.body.begin(), s_.body.end(), -1));
  x_.resize(n_real_);
  u_.resize(n_real_);
  rho_.resize(n_real_);
  mass_.resize(n_real_);
  kind_.resize(n_real_);
  normal_.resize(n_real_);
  depth_.resize(n_real_);
  for (std::size_t j = 0; j < n_real_; ++j) {
    const std::size_t i = order[j];
    x_[j] = s_.x[i];
    u_[j] = s_.v[i];
    rho_[j] = s_.rho[i];
    mass_[j] = s_.mass[i];
    kind_[j] = s_.body[i];
    normal_[j] = s_.normal[i];
    depth_[j] = s_.depth[i];
  }
  s_.x.clear();
  s_.v.clear();
  s_.rho.clear();
  s_.mass.clear();
  s_.body.clear();
  s_.normal.clear();
  s_.depth.clear();
}

template <int D>
Vec<D> Solver<D>::body_velocity(int k, double t) const {
  const RigidBody<D>& b = s_.bodies[static_cast<std::size_t>(k)];
  return b.prescribed_velocity ? Vec<D>(b.prescribed_velocity(t)) : b.velocity;
}

template <int D>
void Solver<D>::set_body_velocity(std::size_t k, const Vec<D>& v) {
  RigidBody<D>& b = s_.bodies.at(k);
  if (!b.is_free()) throw std::invalid_argument("set_body_velocity: body " + b.name + " is not free");
  b.velocity = v;
  for (std::size_t i = nf_; i < n_real_; ++i) {
    if (kind_[i] == static_cast<int>(k)) u_[i] = v;
  }
}

template <int D>
double Solver<D>::max_fluid_speed() const {
  double v = 0.0;
  for (std::size_t i = 0; i < nf_; ++i) v = std::max(v, u_[i].norm());
  return v;
}

/// Outflow removal (keep_fluid), reflection of particles that crossed a mirror, periodic wrap.
template <int D>
void Solver<D>::remove_and_reflect() {
  x_.resize(n_real_);
  u_.resize(n_real_);
  rho_.resize(n_real_);
  kind_.resize(n_real_);
  normal_.resize(n_real_);
  depth_.resize(n_real_);
  for (std::size_t i = 0; i < n_real_; ++i) {
    for (const Mirror& m : s_.mirrors) {
      if (i >= nf_ || m.side * (x_[i][m.axis] - m.position) >= 0.0) continue;  // fluid only
      x_[i][m.axis] = 2.0 * m.position - x_[i][m.axis];
      u_[i][m.axis] = -u_[i][m.axis];
      if (i < acc_.size()) acc_[i][m.axis] = -acc_[i][m.axis];  // (or the half-step velocity it carries)
    }
    for (const Periodic& p : s_.periodic) {
      const double L = p.upper - p.lower;
      x_[i][p.axis] -= L * std::floor((x_[i][p.axis] - p.lower) / L);
    }
  }
  if (!s_.keep_fluid) return;
  std::size_t kept = 0;
  for (std::size_t i = 0; i < n_real_; ++i) {
    if (i < nf_ && !s_.keep_fluid(x_[i], s_.bodies)) {
      if (s_.on_removed) s_.on_removed(x_[i], s_.bodies);
      continue;
    }
    x_[kept] = x_[i];
    u_[kept] = u_[i];
    rho_[kept] = rho_[i];
    mass_[kept] = mass_[i];
    kind_[kept] = kind_[i];
    normal_[kept] = normal_[i];
    depth_[kept] = depth_[i];
    if (i < nf_ && i < acc_.size()) {
      acc_[kept] = acc_[i];
      drho_[kept] = drho_[i];
    }
    ++kept;
  }
  const std::size_t removed = n_real_ - kept;
  stats_.removed += static_cast<long>(removed);
  nf_ -= removed;
  n_real_ = kept;
  x_.resize(kept);
  u_.resize(kept);
  rho_.resize(kept);
  mass_.resize(kept);
  kind_.resize(kept);
  normal_.resize(kept);
  depth_.resize(kept);
  if (acc_.size() > nf_) {
    acc_.resize(nf_);
    drho_.resize(nf_);
  }
}

template <int D>
void Solver<D>::build_neighbours() {
  remove_and_reflect();  // all the fluid may have left (a film squeezed out): the bodies then move on their own
  const double h = s_.smoothing_length();
  const double radius = 2.0 * h * (1.0 + s_.numerics.skin);
  // ghosts: every point within `radius` of a mirror, mirrored (also ghosts of ghosts: corners)
  ghost_source_.clear();
  ghost_mirrors_.clear();
  std::vector<std::size_t> source;
  std::vector<unsigned> applied;
  for (std::size_t i = 0; i < n_real_; ++i) {
    source.push_back(i);
    applied.push_back(0u);
  }
  for (std::size_t m = 0; m < s_.mirrors.size(); ++m) {
    const Mirror& mirror = s_.mirrors[m];
    const std::size_t count = source.size();
    for (std::size_t j = 0; j < count; ++j) {
      Vec<D> p = x_[source[j]];
      for (std::size_t k = 0; k < s_.mirrors.size(); ++k) {
        if (applied[j] & (1u << k)) p[s_.mirrors[k].axis] = 2.0 * s_.mirrors[k].position - p[s_.mirrors[k].axis];
      }
      if (std::abs(p[mirror.axis] - mirror.position) < radius) {
        source.push_back(source[j]);
        applied.push_back(applied[j] | (1u << m));
      }
    }
  }
  for (std::size_t j = n_real_; j < source.size(); ++j) {
    ghost_source_.push_back(source[j]);
    ghost_mirrors_.push_back(applied[j]);
  }
  const std::size_t total = n_real_ + ghost_source_.size();
  x_.resize(total);
  u_.resize(total);
  rho_.resize(total);
  kind_.resize(total);
  normal_.resize(total);
  depth_.resize(total);
  p_.resize(total);
  vol_.resize(total);
  w_.resize(total);
  grad_rho_.assign(total, Vec<D>::Zero());
  correction_.assign(total, Eigen::Matrix<double, D, D>::Identity());
  laplacian_scale_.assign(total, 1.0);
  reflection_.assign(total, Vec<D>::Ones());
  for (std::size_t g = 0; g < ghost_source_.size(); ++g) {
    for (std::size_t k = 0; k < s_.mirrors.size(); ++k) {
      if (ghost_mirrors_[g] & (1u << k)) reflection_[n_real_ + g][s_.mirrors[k].axis] *= -1.0;
    }
    // a wall's normal and depth move with it: fixed until the next build
    const std::size_t i = n_real_ + g, src = ghost_source_[g];
    normal_[i] = normal_[src].cwiseProduct(reflection_[i]);
    depth_[i] = depth_[src];
  }
  for (std::size_t g = 0; g < ghost_source_.size(); ++g) kind_[n_real_ + g] = kind_[ghost_source_[g]];
  sync_ghosts();
  const std::size_t nf = nf_;
  list_.build(
      x_, n_real_, radius, s_.periodic, [nf](std::size_t a) { return a >= nf; },
      [this](std::size_t b) { return kind_[b] < 0; });
  x_at_build_.assign(x_.begin(), x_.begin() + static_cast<std::ptrdiff_t>(n_real_));
  pair_factor_.assign(list_.pair_count(), 0.0);
  pair_inverse_.assign(list_.pair_count(), 0.0);
  ++stats_.neighbour_builds;
  acc_.resize(nf_, Vec<D>::Zero());
  drho_.resize(nf_, 0.0);
  div_.resize(nf_, 0.0);
  hoop_rate_.resize(nf_, 0.0);
}

template <int D>
bool Solver<D>::neighbours_stale() const {
  const double half_skin = s_.smoothing_length() * s_.numerics.skin;  // (2h skin) / 2
  const double limit2 = half_skin * half_skin;
  for (std::size_t i = 0; i < n_real_; ++i) {
    if ((x_[i] - x_at_build_[i]).squaredNorm() > limit2) return true;
  }
  // a fluid particle past a mirror (r < 0 in r-z) must be reflected before it is evaluated
  for (const Mirror& m : s_.mirrors) {
    for (std::size_t i = 0; i < nf_; ++i) {
      if (m.side * (x_[i][m.axis] - m.position) < 0.0) return true;
    }
  }
  // a fluid particle that has left the model (the outlet, a film thinner than the particles)
  // leaves in the step it does so, not at the next rebuild: otherwise when it leaves, and so
  // e, would depend on the skin
  bool left = false;
  if (s_.keep_fluid) {
#pragma omp parallel for schedule(static) reduction(|| : left)
    for (std::size_t i = 0; i < nf_; ++i) left = left || !s_.keep_fluid(x_[i], s_.bodies);
  }
  return left;
}

/// Ghost points copy their source's state, mirrored: position and vector fields reflected (the
/// wall normal and depth, fixed between builds, are set in build_neighbours).
template <int D>
void Solver<D>::sync_ghosts() {
  for (std::size_t g = 0; g < ghost_source_.size(); ++g) {
    const std::size_t i = n_real_ + g, src = ghost_source_[g];
    x_[i] = x_[src];
    u_[i] = u_[src];
    grad_rho_[i] = grad_rho_[src];
    correction_[i] = correction_[src];
    laplacian_scale_[i] = laplacian_scale_[src];
    for (std::size_t k = 0; k < s_.mirrors.size(); ++k) {
      if (!(ghost_mirrors_[g] & (1u << k))) continue;
      const int axis = s_.mirrors[k].axis;
      x_[i][axis] = 2.0 * s_.mirrors[k].position - x_[i][axis];
      u_[i][axis] = -u_[i][axis];
      grad_rho_[i][axis] = -grad_rho_[i][axis];
      correction_[i].row(axis) *= -1.0;  // P L P for the reflection P
      correction_[i].col(axis) *= -1.0;
    }
    rho_[i] = rho_[src];
    p_[i] = p_[src];
    vol_[i] = vol_[src];
    w_[i] = s_.axisymmetric() ? x_[i][0] : 1.0;
  }
}

template <int D>
void Solver<D>::evaluate(double t) {
  const TaitEquation eos = s_.eos();
  const bool rz = s_.axisymmetric();
  const double p_floor = s_.numerics.pressure_floor;
  for (RigidBody<D>& b : s_.bodies) {
    if (b.contact && b.is_free()) b.contact_force = b.contact(b.displacement, b.velocity);
  }
  if (s_.pair_contact) s_.pair_contact(s_.bodies);
  for (std::size_t i = 0; i < n_real_; ++i) {
    const double ring = rz ? 2.0 * std::numbers::pi * x_[i][0] : 1.0;
    w_[i] = rz ? x_[i][0] : 1.0;
    if (i < nf_) {
      if (s_.pressure_outlet && s_.pressure_outlet(x_[i])) rho_[i] = s_.fluid.density;
      p_[i] = std::max(eos.pressure(rho_[i]), p_floor);
      vol_[i] = mass_[i] / (ring * rho_[i]);
    } else {
      vol_[i] = mass_[i] / (ring * s_.fluid.density);
    }
  }
  for (std::size_t k = 0; k < s_.bodies.size(); ++k) {
    const RigidBody<D>& b = s_.bodies[k];
    if (b.prescribed_velocity) {
      const double e = 1e-6 * std::max(dt_next_, 1e-12);
      body_acc_[k] =
          (b.prescribed_velocity(t + e) - b.prescribed_velocity(std::max(t - e, 0.0))) / (t + e - std::max(t - e, 0.0));
    } else if (b.is_free()) {
      body_acc_[k] = b.acceleration();
    } else {
      body_acc_[k].setZero();
    }
  }
  sync_ghosts();
  wall_pressure();
  sync_ghosts();
  first_pass();
  sync_ghosts();
  second_pass();
}

template <int D>
void Solver<D>::wall_pressure() {
  const WendlandC2<D> W{s_.smoothing_length()};
  const double support2 = W.support_squared();
  const TaitEquation eos = s_.eos();
  const double p_floor = s_.numerics.pressure_floor;
  const std::vector<Periodic>& periodic = s_.periodic;
#pragma omp parallel for schedule(static)
  for (std::size_t w = nf_; w < n_real_; ++w) {
    const Vec<D> g = s_.body_acceleration - body_acc_[static_cast<std::size_t>(kind_[w])];
    double sum_w = 0.0, sum_p = 0.0;
    for (std::size_t k = list_.begin(w); k < list_.end(w); ++k) {
      const std::size_t f = list_[k];
      Vec<D> x_wf = x_[w] - x_[f];
      minimum_image<D>(x_wf, periodic);
      const double r2 = x_wf.squaredNorm();
      if (r2 >= support2) continue;
      const double wf = W.value(std::sqrt(r2));
      sum_w += wf;
      sum_p += (p_[f] + rho_[f] * g.dot(x_wf)) * wf;
    }
    p_[w] = std::max(sum_w > 0.0 ? sum_p / sum_w : 0.0, p_floor);
    rho_[w] = eos.density(p_[w]);
  }
}

/// The correction matrices, the renormalised density gradient and the velocity divergence.
template <int D>
void Solver<D>::first_pass() {
  using Mat = Eigen::Matrix<double, D, D>;
  const WendlandC2<D> W{s_.smoothing_length()};
  const double support2 = W.support_squared();
  const bool rz = s_.axisymmetric();
  const double cap = s_.numerics.no_slip_cap;
  const double eta2 = 0.01 * W.h * W.h;
  const bool normalise = s_.numerics.normalise_laplacian;
  const std::vector<Periodic>& periodic = s_.periodic;
#pragma omp parallel for schedule(static)
  for (std::size_t a = 0; a < nf_; ++a) {
    Mat M = Mat::Zero(), G = Mat::Zero();
    Vec<D> g_rho = Vec<D>::Zero();
    double second_moment = 0.0;
    for (std::size_t k = list_.begin(a); k < list_.end(a); ++k) {
      const std::size_t b = list_[k];
      Vec<D> x_ab = x_[a] - x_[b];
      minimum_image<D>(x_ab, periodic);
      const double r2 = x_ab.squaredNorm();
      if (r2 >= support2) {
        pair_factor_[k] = 0.0;  // the second pass skips it too
        continue;
      }
      const double F = W.gradient_factor(std::sqrt(r2)), inverse = 1.0 / (r2 + eta2);
      pair_factor_[k] = F;
      pair_inverse_[k] = inverse;
      const Vec<D> grad = (F * vol_[b]) * x_ab;  // V_b grad W_ab
      second_moment -= vol_[b] * F * r2 * r2 * inverse;
      const Vec<D> du = kind_[b] < 0 ? Vec<D>(u_[b] - u_[a])
                                     : Vec<D>(no_slip_factor<D>(x_ab, normal_[b], depth_[b], cap) * (u_[b] - u_[a]));
      M.noalias() -= x_ab * grad.transpose();  // sum V_b (x_b - x_a) grad W^T
      G.noalias() += grad * du.transpose();
      g_rho += (rho_[b] - rho_[a]) * grad;
    }
    const Mat L = regularised_inverse<D>(M);
    grad_rho_[a] = L * g_rho;
    div_[a] = (L * G).trace() + (rz ? u_[a][0] / x_[a][0] : 0.0);
    correction_[a] = L;
    // the response K = second_moment / D is taken no smaller than a flat free surface's, 1/2: a
    // particle with less support (one left alone in an opening void, whose only neighbour may be
    // its own mirror image a vanishing distance away) would otherwise get a damping of rate
    // ~ nu D / r^2 from that one pair, beyond any explicit step (a lone particle on the mid-plane
    // ran away so: 1.8 km/s, 35 rho0, in 30 steps)
    laplacian_scale_[a] = normalise ? D / std::max(second_moment, 0.5 * D) : 1.0;
  }
}

/// Momentum, continuity with delta-SPH, and the reaction of the wall pair forces on the bodies.
template <int D>
void Solver<D>::second_pass() {
  const double h = s_.smoothing_length();
  const bool rz = s_.axisymmetric();
  const double mu = s_.fluid.viscosity;
  const double cap = s_.numerics.no_slip_cap;
  const double delta_coefficient = s_.numerics.delta * h * s_.fluid.sound_speed;
  const std::vector<Periodic>& periodic = s_.periodic;
  const std::size_t n_bodies = s_.bodies.size();
  // each fluid particle's reaction on each body, summed below in particle order: the forces, and
  // so every digit of a run, do not depend on how many threads shared the loop
  reaction_.resize(nf_ * n_bodies);
#pragma omp parallel for schedule(static)
  for (std::size_t a = 0; a < nf_; ++a) {
    Vec<D>* local = reaction_.data() + a * n_bodies;
    for (std::size_t k = 0; k < n_bodies; ++k) local[k].setZero();
    Vec<D> acc = Vec<D>::Zero();
    double diffusion = 0.0;
    const double wa = w_[a], inv_rho_wa = 1.0 / (rho_[a] * wa), pa_wa = p_[a] * wa;
    const double nu_a = mu / rho_[a];
    for (std::size_t k = list_.begin(a); k < list_.end(a); ++k) {
      const std::size_t b = list_[k];
      Vec<D> x_ab = x_[a] - x_[b];
      minimum_image<D>(x_ab, periodic);
      const double F = pair_factor_[k];
      if (F == 0.0) continue;
      const double r2 = x_ab.squaredNorm(), inverse = pair_inverse_[k];
      const double Vb = vol_[b];
      const bool wall = kind_[b] >= 0;
      const Vec<D> u_ab =
          wall ? Vec<D>(no_slip_factor<D>(x_ab, normal_[b], depth_[b], cap) * (u_[a] - u_[b])) : Vec<D>(u_[a] - u_[b]);
      // corrected, still antisymmetric: (p_a w_a L_a + p_b w_b L_b) grad W (walls: L_a)
      const auto& Lb = wall ? correction_[a] : correction_[b];
      const Vec<D> pressure_pair = (-Vb * inv_rho_wa * F) * (pa_wa * correction_[a] + (p_[b] * w_[b]) * Lb) * x_ab;
      const double scale =
          wall ? 2.0 * laplacian_scale_[a] : 4.0 / (1.0 / laplacian_scale_[a] + 1.0 / laplacian_scale_[b]);
      const double viscous = nu_a * Vb * scale * F * r2 * inverse;
      Vec<D> pair = pressure_pair + viscous * u_ab;
      // r-z: this pair's share of nu (1/r) du/dr, the corrected gradient's (L grad W) . e_r
      if (rz) pair -= (nu_a / wa) * Vb * F * (correction_[a].row(0).dot(x_ab)) * u_ab;
      acc += pair;
      if (wall) {
        // a ghost wall point b' stands for the real wall b meeting the mirrored fluid a':
        // its reaction on the body is the pair force reflected back
        local[static_cast<std::size_t>(kind_[b])] -= mass_[a] * pair.cwiseProduct(reflection_[b]);
      } else {
        const Vec<D> psi = (-2.0 * (rho_[b] - rho_[a]) * inverse) * x_ab - (grad_rho_[a] + grad_rho_[b]);
        diffusion += Vb * F * psi.dot(x_ab);
      }
    }
    if (rz) {
      const double r = x_[a][0];
      acc[0] += p_[a] / (rho_[a] * r);
      hoop_rate_[a] = nu_a / (r * r);  // -nu u_r / r^2, integrated semi-implicitly in step()
    }
    acc_[a] = acc + s_.body_acceleration;
    drho_[a] = -rho_[a] * div_[a] + delta_coefficient * diffusion;
  }
  for (std::size_t k = 0; k < n_bodies; ++k) {
    Vec<D> force = Vec<D>::Zero();
    for (std::size_t a = 0; a < nf_; ++a) force += reaction_[a * n_bodies + k];
    s_.bodies[k].fluid_force = force;
  }
}

template <int D>
void Solver<D>::choose_time_step() {
  const double h = s_.smoothing_length();
  const TaitEquation eos = s_.eos();
  // the sound speed of the largest pressure the fluid carries (c grows with p): a particle in the
  // outlet has its pressure held at 0 whatever continuity does to its density, which therefore
  // must not set the step (it drifted to 1.4 rho0 there, and the step to a third)
  double p_max = s_.numerics.pressure_floor, v_max = 0.0, a_max = 0.0;
  bool finite = true;
  for (std::size_t a = 0; a < nf_; ++a) {
    finite = finite && std::isfinite(rho_[a]) && u_[a].allFinite() && acc_[a].allFinite() && std::isfinite(drho_[a]);
    p_max = std::max(p_max, p_[a]);
    v_max = std::max(v_max, u_[a].norm());
    a_max = std::max(a_max, acc_[a].norm());
  }
  for (const RigidBody<D>& b : s_.bodies) {
    finite = finite && b.velocity.allFinite() && b.fluid_force.allFinite();
    v_max = std::max(v_max, b.velocity.norm());
    if (b.is_free()) a_max = std::max(a_max, b.acceleration().norm());
  }
  if (!finite) {
    throw std::runtime_error(fmt_time("the fluid or body state is not finite", t_, stats_.steps));
  }
  const double nu = s_.fluid.viscosity / s_.fluid.density;
  const double c_max = eos.sound_speed(eos.density(p_max));
  stats_.limit_acoustic = s_.numerics.cfl * h / (c_max + v_max);
  stats_.limit_viscous = s_.numerics.viscous_step(D, h, nu);
  stats_.limit_force = a_max > 0.0 ? s_.numerics.force_factor * std::sqrt(h / a_max) : 1e300;
  dt_next_ = std::min({stats_.limit_acoustic, stats_.limit_viscous, stats_.limit_force});
  if (!(dt_next_ > 0.0) || !std::isfinite(dt_next_)) {
    throw std::runtime_error(fmt_time("the time step is not positive and finite", t_, stats_.steps));
  }
}

template <int D>
void Solver<D>::step(double not_after) {
  double dt = dt_next_;
  if (t_ + dt > not_after) dt = not_after - t_;
  const double half = 0.5 * dt;
  // a cavitating particle keeps the density of the pressure floor (the cavity opens between
  // particles instead): continuity would otherwise drive its density to zero and below
  const double rho_floor = s_.eos().density(s_.numerics.pressure_floor);
  // kick and drift the fluid; keep the half-step state
  std::vector<Vec<D>> u_half(nf_);
  std::vector<double> rho_half(nf_);
  for (std::size_t a = 0; a < nf_; ++a) {
    u_half[a] = u_[a] + half * acc_[a];
    u_half[a][0] -= half * hoop_rate_[a] * u_[a][0];
    rho_half[a] = std::max(rho_[a] + half * drho_[a], rho_floor);
    x_[a] += dt * u_half[a];
    u_[a] = u_half[a] + half * acc_[a];  // predicted velocity for the evaluation
    u_[a][0] /= 1.0 + half * hoop_rate_[a];
    rho_[a] = std::max(rho_[a] + dt * drho_[a], rho_floor);  // predicted density
  }
  // bodies: kinematic at the midpoint velocity, free by the same kick-drift-kick
  std::vector<Vec<D>> body_half(s_.bodies.size());
  std::vector<Vec<D>> shift(s_.bodies.size(), Vec<D>::Zero());
  for (std::size_t k = 0; k < s_.bodies.size(); ++k) {
    RigidBody<D>& b = s_.bodies[k];
    if (b.prescribed_velocity) {
      shift[k] = dt * b.prescribed_velocity(t_ + half);
      b.velocity = b.prescribed_velocity(t_ + dt);
    } else if (b.is_free()) {
      const Vec<D> a = b.acceleration();
      body_half[k] = b.velocity + half * a;
      shift[k] = dt * body_half[k];
      b.velocity += dt * a;
    }
    b.displacement += shift[k];
  }
  for (std::size_t i = nf_; i < n_real_; ++i) {
    x_[i] += shift[static_cast<std::size_t>(kind_[i])];
    u_[i] = s_.bodies[static_cast<std::size_t>(kind_[i])].velocity;
  }
  t_ += dt;
  if (neighbours_stale()) {
    // a rebuild may remove and reorder fluid particles: carry the half-step state along
    for (std::size_t a = 0; a < nf_; ++a) {
      acc_[a] = u_half[a];  // borrowed as storage through the compaction
      drho_[a] = rho_half[a];
    }
    build_neighbours();
    for (std::size_t a = 0; a < nf_; ++a) {
      u_half[a] = acc_[a];
      rho_half[a] = drho_[a];
    }
    u_half.resize(nf_);
    rho_half.resize(nf_);
  }
  evaluate(t_);
  for (std::size_t a = 0; a < nf_; ++a) {
    u_[a] = u_half[a] + half * acc_[a];
    u_[a][0] /= 1.0 + half * hoop_rate_[a];  // Crank-Nicolson for the stiff r-z hoop term
    rho_[a] = std::max(rho_half[a] + half * drho_[a], rho_floor);
  }
  for (std::size_t k = 0; k < s_.bodies.size(); ++k) {
    RigidBody<D>& b = s_.bodies[k];
    if (!b.prescribed_velocity && b.is_free()) {
      b.velocity = body_half[k] + half * b.acceleration();
    }
  }
  for (std::size_t i = nf_; i < n_real_; ++i) u_[i] = s_.bodies[static_cast<std::size_t>(kind_[i])].velocity;
  ++stats_.steps;
  choose_time_step();
}

template class Solver<2>;
template class Solver<3>;

}  // namespace pendular::sph
