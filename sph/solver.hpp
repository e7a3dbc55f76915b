#pragma once
/// Weakly compressible SPH of a viscous liquid between rigid bodies (the scheme of the
/// seed's section II.C with the choices argued in docs/sph.md).
///
/// Per fluid particle a, with x_ab = x_a - x_b, grad W_ab = F(r) x_ab (Wendland C2), V the
/// particle's volume (r-z: meridian area), w the ring weight (r-z: the signed r, else 1):
///  - continuity (seed Eq. 17) with the Bonet-Lok corrected divergence and delta-SPH:
///      d rho_a/dt = -rho_a [ tr(L_a sum_b V_b grad W_ab (u_b - u_a)^T) + u_r,a / r_a ]
///    (a wall point b enters with the no-slip velocity of the viscous term below, normal part
///    included: the wall's velocity field continued linearly through the wall)
///                   + delta h C0 sum_{b fluid} V_b psi_ab . grad W_ab,
///      psi_ab = -2 (rho_b - rho_a) x_ab / (r^2 + 0.01 h^2) - (<grad rho>_a + <grad rho>_b)
///    (Antuono, Colagrossi & Marrone 2010/2012, Comput. Phys. Commun. 181/183; the renormalised
///    density gradient <grad rho> = L_a sum_b V_b (rho_b - rho_a) grad W_ab);
///  - momentum (seed Eq. 16): the pressure term in the pairwise antisymmetric, corrected form
///      -(1 / (rho_a w_a)) sum_b V_b (p_a w_a L_a + p_b w_b L_b) grad W_ab
///    (the kernel correction in the pressure force as SPHinXsys uses it; without L the lattice's
///    moment matrix, about 0.96 I at h = 1.3 dx, biases every pressure gradient by 4 %),
///    and the Morris, Fox & Zhu (1997) viscous term with the 0.01 h^2 regularisation,
///      (mu / rho_a) sum_b 2 V_b (u_a - u_b) x_ab . grad W_ab / (r^2 + 0.01 h^2),
///    in r-z the meridian-plane Laplacian, to which nu (1/r) du/dr (the corrected gradient, pair
///    by pair) is added: the conservative (1/r) div(r grad u) with signed radii gives ghost
///    pairs across the axis negative weights, which was unstable. Optionally (Numerics::normalise_laplacian) each pair
///    is scaled by 2 / (K_a + K_b), K_a = -(1/D) sum_b V_b r^4 F / (r^2 + 0.01 h^2), the operator's own response to a
///    quadratic (K = 1 for the exact Laplacian; taken at least 1/2, a free surface's, so that a lone particle's
///    single close pair cannot make the term stiffer than the step): this removes the few-percent bias the Morris
///    operator has at a fixed h / dx (3.7 % at 1.3, rung 0), keeping the pairs antisymmetric; the r-z hoop terms p_a /
///    (rho_a r_a) - nu u_r,a / r_a^2 (the latter Crank-Nicolson in the step: near the axis it is stiffer than the
///    viscous time step allows) complete the radial equation (Du_r/Dt = -dp/dr / rho + nu [lap u_r + (1/r) du_r/dr -
///    u_r / r^2]);
///  - walls: boundary particles of rigid bodies, no slip by the per-pair mirror velocity
///    u_b = v_w - (d_b / d_a)(u_a - v_w), d the distances to the wall surface (Morris, Fox & Zhu
///    1997; d_b = d_a is the plain mirror 2 v_w - u_a of SPHinXsys), pressure extrapolated from the fluid (Adami, Hu &
///    Adams 2012, J. Comput. Phys. 231, 7057): p_w = (sum_f p_f W_wf + (g - a_w) . sum_f rho_f x_wf W_wf) / sum_f W_wf,
///    density from the inverse Tait law;
///  - the force on a body is the exact reaction of the fluid-wall pair terms, -sum m_a a_ab
///    (in r-z m_a is the ring mass, so F_z = sum f_z 2 pi r);
///  - cavitation: p = max(p_Tait(rho), p_floor) (Numerics::pressure_floor), and a particle's density
///    not below the floor's, rho >= p_Tait^-1(p_floor): the liquid holds no more tension than p_floor
///    and a separating film opens cavities between particles (without the floor WCSPH's
///    tensile instability clumps them, and continuity drives a stretched particle's density to 0);
///  - time step dt = min(cfl h / (c_max + |v|_max), 0.125 (2/D) h^2 / nu, 0.25 sqrt(h / |a|_max)),
///    |a|_max over the fluid and the free bodies, with
///    c_max the Tait sound speed at the largest fluid pressure of the last evaluation (an outlet
///    particle's pressure is held at 0, whatever its density), and a kick-drift-kick step with
///    one evaluation per step.
/// Symmetry planes and the r-z axis are mirror ghosts; periodic axes use the minimum image.
#include <cstddef>
#include <vector>

#include "sph/neighbour_list.hpp"
#include "sph/system.hpp"

namespace pendular::sph {

struct SolverStatistics {
  long steps = 0;
  long neighbour_builds = 0;
  long removed = 0;  ///< fluid particles that left the domain (keep_fluid)
  double limit_acoustic = 0.0, limit_viscous = 0.0, limit_force = 0.0;  ///< last step's limits [s]
};

template <int D>
class Solver {
 public:
  /// Checks the set-up (throws std::invalid_argument naming what is wrong), puts the fluid
  /// first and evaluates the initial rates. A state that is not finite (here or in step())
  /// throws std::runtime_error saying when.
  explicit Solver(System<D> system);

  /// One step of the size the stability limits allow (never past `not_after`).
  void step(double not_after = 1e300);
  /// Steps until time t_end; `observe` (if given) runs after every step.
  template <class Observer>
  void advance_to(double t_end, Observer&& observe) {
    while (t_ < t_end * (1.0 - 1e-14)) {
      step(t_end);
      observe(*this);
    }
  }
  void advance_to(double t_end) {
    advance_to(t_end, [](const Solver&) {});
  }

  [[nodiscard]] double time() const noexcept { return t_; }
  [[nodiscard]] double next_time_step() const noexcept { return dt_next_; }
  /// The set-up; its particle arrays are moved into the solver (read them through the accessors).
  [[nodiscard]] const System<D>& system() const noexcept { return s_; }
  [[nodiscard]] const RigidBody<D>& body(std::size_t k) const { return s_.bodies.at(k); }
  [[nodiscard]] std::size_t fluid_count() const noexcept { return nf_; }
  [[nodiscard]] std::size_t particle_count() const noexcept { return n_real_; }
  // Particles [0, particle_count()): fluid first, then boundary particles.
  [[nodiscard]] const Vec<D>& position(std::size_t i) const { return x_[i]; }
  [[nodiscard]] const Vec<D>& velocity(std::size_t i) const { return u_[i]; }
  [[nodiscard]] double density(std::size_t i) const { return rho_[i]; }
  [[nodiscard]] double pressure(std::size_t i) const { return p_[i]; }
  [[nodiscard]] double mass(std::size_t i) const { return mass_[i]; }
  /// -1 for fluid, else the index of the body the particle belongs to.
  [[nodiscard]] int owner(std::size_t i) const { return kind_[i]; }
  [[nodiscard]] const SolverStatistics& statistics() const noexcept { return stats_; }
  /// Sets free body k's velocity (an instantaneous rebound); the next step starts from it.
  void set_body_velocity(std::size_t k, const Vec<D>& v);
  /// Largest fluid speed [m/s].
  [[nodiscard]] double max_fluid_speed() const;

 private:
  void take_particles();
  void remove_and_reflect();
  void build_neighbours();
  bool neighbours_stale() const;
  void sync_ghosts();
  void evaluate(double t);
  void wall_pressure();
  void first_pass();
  void second_pass();
  void choose_time_step();
  Vec<D> body_velocity(int k, double t) const;

  System<D> s_;
  std::size_t nf_ = 0;      ///< fluid particles [0, nf_), walls [nf_, n_real_)
  std::size_t n_real_ = 0;  ///< then ghosts [n_real_, x_.size())
  double t_ = 0.0;
  double dt_next_ = 0.0;
  SolverStatistics stats_;

  // per point (real then ghost): what pair sums read
  std::vector<Vec<D>> x_, u_, grad_rho_;
  std::vector<double> rho_, p_, vol_, w_;
  std::vector<double> laplacian_scale_;
  std::vector<Vec<D>> reflection_;  ///< +-1 per axis: the mirrors a ghost point went through  ///< 1 / K_a, the
                                    ///< Laplacian's normalisation (fluid)
  std::vector<int> kind_;           ///< -1 fluid (or its ghost), else body index
  std::vector<double> mass_;        ///< real particles
  std::vector<Vec<D>> normal_;      ///< boundary points: wall normal (mirrored for ghosts)
  std::vector<double> depth_;       ///< boundary points: depth behind the wall surface
  // ghosts: the real point they mirror and the mirrors applied (bit k: mirror k)
  std::vector<std::size_t> ghost_source_;
  std::vector<unsigned> ghost_mirrors_;
  // per real fluid particle
  std::vector<Vec<D>> acc_;
  std::vector<double> drho_, div_;
  std::vector<Eigen::Matrix<double, D, D>> correction_;  ///< Bonet-Lok L_a
  std::vector<double> hoop_rate_;                        ///< r-z: nu / r^2 of the viscous hoop term (0 otherwise)
  std::vector<Vec<D>> body_acc_;                         ///< per body, for the wall pressure (Adami's a_w)
  std::vector<Vec<D>> reaction_;  ///< per fluid particle and body: the particle's force on the body

  VerletList<D> list_;
  // per listed pair of a fluid centre, from the first pass for the second: F = (dW/dr) / r
  // (0 beyond the support) and 1 / (r^2 + 0.01 h^2)
  std::vector<double> pair_factor_, pair_inverse_;
  std::vector<Vec<D>> x_at_build_;
};

extern template class Solver<2>;
extern template class Solver<3>;

}  // namespace pendular::sph
