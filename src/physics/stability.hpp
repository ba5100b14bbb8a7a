// Stable time step of velocity Verlet for the linearised PMB model (seed Eqs. 1-2): plain
// functions, no PETSc.  Verlet is stable for dt < 2 / sqrt(lambda_max), lambda_max the largest
// eigenvalue of M^-1 K.
#pragma once
#include <cstddef>
#include <cstdint>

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
