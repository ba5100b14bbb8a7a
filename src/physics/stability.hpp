// Stable time step of velocity Verlet for the linearised PMB model (seed Eqs. 1-2): plain
// functions, no PETSc.  Verlet is stable for dt < 2 / sqrt(lambda_max), lambda_max the largest
// eigenvalue of M^-1 K.
#pragma once
#include <cstddef>
#include <cstdint>
#include <functional>

namespace icepd {

// Largest eigenvalue of the dynamical matrix of an infinite simple cubic lattice with one bond per
// stencil offset: D(k) = sum_b kb_b e_b e_b^T (1 - cos(k . d_b)), e_b = d_b / |d_b|, over the
// Brillouin zone k dx in [-pi, pi]^3.  off3: nb integer offsets (3 per bond, both directions);
// kb: per bond c_b V_j / (rho |xi_b|) (1/s^2).  The linearised bond force is
// c V_j (e.eta) e / |xi| (Eq. 2 for small eta), so M^-1 K of the lattice is D(k) on plane waves.
// A finite piece of the lattice (points removed, bonds broken or cut by a surface) has a stiffness
// matrix below a principal submatrix of the lattice's, so its lambda_max is at most this
// (Cauchy interlacing): an upper bound for any piece, however cut.  The maximum is searched on a
// grid over the irreducible octant then refined; returns lambda_max and the wave vector k dx
// where it is attained (kstar, 3 numbers, may be null).
double lattice_lambda_max(size_t nb, const int32_t *off3, const double *kb, double *kstar);

// Verlet's stability factor for a damper of zeta (fraction of critical) on the highest mode:
// dt_damped = dt_undamped (sqrt(1 + zeta^2) - zeta) (central differences, Belytschko et al.,
// "Nonlinear finite elements", Sec. 6.2).
double damped_stability_factor(double zeta);

} // namespace icepd

namespace icepd {
// The sharp limit of the whole model at t = 0, by Weyl's inequality: lambda_max(M^-1 (K_bonds +
// K_contact + K_repulsion)) <= lambda_bonds + lambda_contact + lambda_repulsion, then the contact
// damper's factor.  Uniform point mass m (kg).
struct StepLimitInput {
  size_t nb = 0;                  // stencil bonds (both directions)
  const int32_t *off3 = nullptr;  // their integer offsets
  const double *kb = nullptr;     // c_b V_j / (m_i |xi_b|) per bond (1/s^2), the uncorrected lattice
  double corr_max = 1;            // largest surface-correction factor of any bond (1 without): K <= corr_max K_lattice
  double k_contact = 0;           // penalty stiffness per point (N/m), diagonal: one structure touches a point at a time
  double zeta = 0;                // contact damping, fraction of critical for a point on the penalty spring alone
  double k_repulsion = 0;         // repulsion spring per pair (N/m); a point has at most 12 partners closer than dx
  double mass = 0;                // point mass (kg)
};
struct StepLimit {
  double lambda_bonds = 0, lambda_contact = 0, lambda_repulsion = 0; // (1/s^2)
  double zeta_mode = 0;  // the damper's zeta on the highest mode: zeta sqrt(lambda_contact / lambda)
  double damping = 1;    // damped_stability_factor(zeta_mode)
  double k_star[3] = {0, 0, 0}; // wave vector k dx of the bonds' highest mode
  double dt = 0;         // 2 / sqrt(lambda) x damping, rounded down (s)
};
StepLimit verlet_step_limit(const StepLimitInput &in);
} // namespace icepd

namespace icepd {
// The top of the spectrum from k steps of Lanczos on a symmetric operator A: alpha (k diagonal
// entries of the tridiagonal T_k) and beta (k off-diagonals: beta[j] = |w_j| after step j, so
// beta[k-1] is the norm of the last residual).  theta is T_k's largest eigenvalue (a Ritz value,
// never above lambda_max(A)); residual = beta[k-1] |s_k|, s the eigenvector's last component, is
// |A y - theta y| for the Ritz vector y: some eigenvalue of A lies within it of theta.
// theta + residual is the estimate of lambda_max used from above (exact arithmetic and a converged
// top pair; loss of orthogonality only repeats converged values, it does not move them).
struct RitzTop {
  double theta = 0, residual = 0;
};
RitzTop tridiagonal_top(size_t k, const double *alpha, const double *beta);

// Plain Lanczos for the top eigenvalue of a symmetric operator on vectors of n local entries
// (no reorthogonalisation: the top pair converges first, and lost orthogonality only repeats a
// converged value).  apply(v, Av) returns nonzero on failure (returned as is); dot(a, b) is the
// global inner product (a sum over ranks).  Stops when T_k's top residual is at most rtol of it
// (checked every 10 steps), after max_it steps, or on an invariant subspace.
struct LanczosTop {
  RitzTop top;
  int iterations = 0;
  int error = 0;
};
LanczosTop lanczos_top(size_t n, const double *v0, const std::function<int(const double *, double *)> &apply,
                       const std::function<double(const double *, const double *)> &dot, int max_it, double rtol);

// A start vector that depends on the point's lattice index only (so on any rank count the same
// vector): 3 numbers in [-1, 1) from a hash of (i, j, k).
void lattice_keyed_vector(const int32_t ijk[3], double out[3]);

// dt rounded down to 4 significant digits: the same step from estimates that differ in the
// last bits (sums over a different number of ranks).
double round_down_4(double dt);
} // namespace icepd
