/*
 * The blade-element quasi-steady model (doc/theory.md, section 10.2): per
 * strip, at two Gauss points along the span (exact for the force and root
 * moment of a rigid wing in rotation, whose |U|^2 is quadratic in x):
 *  - air velocity relative to the pitch-axis point X_a = (x, y_a, w_a),
 *    U = U_B - omega x X_a - w_a' e_z, spanwise component removed; U_c, U_n
 *    its components along the deformed chord and normal; alpha =
 *    atan2(|U_n|, |U_c|);
 *  - translational: F_t = 1/2 rho C_N(alpha) |U|^2 c along the normal with
 *    the sign of U_n, at the centre of pressure y_le + d_cp c; the chordwise
 *    part 1/2 rho C_T |U|^2 c (C_T = C_D cos alpha - C_L sin alpha) is
 *    reported, not applied (it does not bend a Kirchhoff plate);
 *  - rotational (Sane & Dickinson 2002): F_r = -C_rot rho |U| omega_a c^2
 *    along the normal, C_rot = pi (0.75 - x0_hat), omega_a = omega_x + the
 *    section's twist rate: the lift of the normal air velocity -omega_a (y_3/4
 *    - y_a) that the pitch rotation induces at the three-quarter chord; at
 *    mid-chord;
 *  - added mass (Sedov): a mass matrix (strips.c) and the load of the rigid
 *    motion's normal acceleration a_z = a0_z + omega_dot_x y - omega_dot_y x
 *    + omega_z (omega_x x + omega_y y).
 * The section's heave and pitch come from the best-fit plane of w over the
 * strip; the strip's force and moments become the load of a linear pressure
 * with the same resultants (strips.c).
 */
#include <math.h>
#include <string.h>

#include "../core/core.h"
#include "aero_impl.h"

static void cross(const double a[3], const double b[3], double c[3]) {
  c[0] = a[1] * b[2] - a[2] * b[1];
  c[1] = a[2] * b[0] - a[0] * b[2];
  c[2] = a[0] * b[1] - a[1] * b[0];
}

static void add_force(flapfe_aero_loads *L, const double r[3], const double F[3]) {
  double m[3];
  cross(r, F, m);
  for (int k = 0; k < 3; ++k) L->force[k] += F[k], L->moment[k] += m[k];
}

/* The section force F and moments My (about y = yc), Mx (about x = xc) of
 * strip k for its heave h, pitch ph and their rates (the physics of this
 * file, shared by the full-order and the reduced-order evaluations). */
int flapfe_be_strip(const flapfe_aero *a, const flapfe_rigid_state *s, const double ub[3],
                    size_t k, const double hs[4], double out[3], double *strips,
                    flapfe_aero_loads *L) {
  const unsigned terms = a->be.terms;
  const double zero3[3] = {0, 0, 0};
  const double *w = s ? s->omega : zero3;
  const double rho = a->rho, ya = a->be.pitch_axis, gp = 0.5 / sqrt(3.0);
  const flapfe_strip *sp = &a->strips[k];
  const double c = sp->c, width = sp->x1 - sp->x0, xm = 0.5 * (sp->x0 + sp->x1);
  const double h = hs[0], ph = hs[1], hd = hs[2], phd = hs[3];
  const double nrm = sqrt(1.0 + ph * ph);
  const double n[3] = {0.0, -ph / nrm, 1.0 / nrm}, ec[3] = {0.0, 1.0 / nrm, ph / nrm};
  const double omega_a = w[0] + phd, xhat0 = (ya - sp->yle) / c;
  double F = 0.0, My = 0.0, Mx = 0.0, al_sum = 0.0, sp_sum = 0.0;
  for (int g = 0; g < 2; ++g) {
    const double x = xm + (g ? gp : -gp) * width, wg = 0.5 * width;
    const double Xa[3] = {x, ya, h + ph * (ya - sp->yc)};
    double wxX[3];
    cross(w, Xa, wxX);
    double U[3] = {0.0, ub[1] - wxX[1], ub[2] - wxX[2] - (hd + phd * (ya - sp->yc))};
    const double Un = U[1] * n[1] + U[2] * n[2], Uc = U[1] * ec[1] + U[2] * ec[2];
    const double U2 = Un * Un + Uc * Uc, speed = sqrt(U2);
    const double alpha = atan2(fabs(Un), fabs(Uc));
    al_sum += alpha, sp_sum += speed;
    double Ft = 0.0, Ftan = 0.0, Fr = 0.0, ycp = sp->yle;
    if (terms & FLAPFE_AERO_TRANSLATIONAL) {
      double cl, cd;
      const int st = flapfe_aero_coefficients(a, alpha, &cl, &cd);
      if (st) return st;
      /* cos and sin of alpha from the velocity components (no trigonometry) */
      const double ca = speed > 0.0 ? fabs(Uc) / speed : 1.0, sa = speed > 0.0 ? fabs(Un) / speed : 0.0;
      const double cn = cl * ca + cd * sa, ct = cd * ca - cl * sa;
      Ft = 0.5 * rho * cn * U2 * c * (Un >= 0.0 ? 1.0 : -1.0);
      Ftan = 0.5 * rho * ct * U2 * c * (Uc >= 0.0 ? 1.0 : -1.0);
      const double dcp = a->be.cop >= 0.0 ? a->be.cop : 0.82 * alpha / FLAPFE_PI + 0.05;
      ycp = sp->yle + dcp * c;
    }
    if (terms & FLAPFE_AERO_ROTATIONAL)
      Fr = -FLAPFE_PI * (0.75 - xhat0) * rho * speed * omega_a * c * c;
    F += wg * (Ft + Fr);
    My += wg * Ft * (ycp - sp->yc);
    Mx += wg * (Ft + Fr) * (x - sp->xc);
    if (L) {
      const double rt[3] = {x, ycp, 0.0}, rr[3] = {x, sp->yc, 0.0};
      double Fv[3];
      for (int d = 0; d < 3; ++d) Fv[d] = wg * Ft * n[d];
      add_force(L, rt, Fv);
      for (int d = 0; d < 3; ++d) L->term_force[0][d] += Fv[d];
      for (int d = 0; d < 3; ++d) Fv[d] = wg * Fr * n[d];
      add_force(L, rr, Fv);
      for (int d = 0; d < 3; ++d) L->term_force[1][d] += Fv[d];
      for (int d = 0; d < 3; ++d) Fv[d] = wg * Ftan * ec[d];
      add_force(L, rt, Fv);
      for (int d = 0; d < 3; ++d) L->term_force[0][d] += Fv[d], L->tangential[d] += Fv[d];
      /* the air's normal velocity relative to the chord point y is
       * U_n - omega_a (y - y_a): the wing moves at minus that */
      L->power -= wg * (Ft * (Un - omega_a * (ycp - ya)) + Fr * (Un - omega_a * (sp->yc - ya)));
    }
  }
  out[0] = F, out[1] = My, out[2] = Mx;
  if (strips) {
    strips[4 * k] = sp->xc, strips[4 * k + 1] = 0.5 * al_sum;
    strips[4 * k + 2] = 0.5 * sp_sum, strips[4 * k + 3] = F / width;
  }
  return FLAPFE_OK;
}

int flapfe_be_eval(const flapfe_aero *a, const flapfe_rigid_state *s, const double *q,
                   const double *v, double *f, double *strips, flapfe_aero_loads *L) {
  double ub[3];
  flapfe_aero_body_stream(a, s, ub);
  for (size_t k = 0; k < a->ns; ++k) {
    double hs[4], out[3];
    flapfe_strip_state(a, k, q, &hs[0], &hs[1]);
    flapfe_strip_state(a, k, v, &hs[2], &hs[3]);
    const int st = flapfe_be_strip(a, s, ub, k, hs, out, strips, L);
    if (st) return st;
    if (f) flapfe_strip_load(a, k, out[0], out[1], out[2], f);
  }
  return FLAPFE_OK;
}

void flapfe_be_added_mass_coefficients(const flapfe_rigid_state *s, double c[3]) {
  /* f = -int mu N_w^T a_z dA, a_z the rigid motion's normal acceleration
   * a0_z + omega_dot_x y - omega_dot_y x + omega_z (omega_x x + omega_y y) */
  const double *w = s->omega, *wd = s->omega_dot;
  c[0] = -s->a0[2], c[1] = -(-wd[1] + w[2] * w[0]), c[2] = -(wd[0] + w[2] * w[1]);
}

int flapfe_be_added_mass_eval(const flapfe_aero *a, const flapfe_rigid_state *s, double *f) {
  if (!s) return FLAPFE_OK;
  double c[3];
  flapfe_be_added_mass_coefficients(s, c);
  for (size_t i = 0; i < a->mo->ndof; ++i)
    f[i] += c[0] * a->g[0][i] + c[1] * a->g[1][i] + c[2] * a->g[2][i];
  return FLAPFE_OK;
}
