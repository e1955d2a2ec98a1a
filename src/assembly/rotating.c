/*
 * Rotating-frame terms as affine combinations of time-independent bases
 * (doc/theory.md, section 4). In the body frame a material point X + d has the
 * inertial acceleration a0 + d'' + 2 w x d' + w' x (X + d) + w x (w x (X + d)),
 * which gives, with S_ab = int rho h N_a^T N_b dA (a, b in x, y, z),
 *   G    = 2 [w_x (S_yz^T - S_yz) + w_y (S_xz - S_xz^T) + w_z (S_xy^T - S_xy)]
 *   K_wd = the same with w' and factor 1
 *   K_ww = sum_ab (w_a w_b - |w|^2 delta_ab) S_ab
 *   F_in = -sum_a [a0_a f_a + sum_{c = x, y} C_ac f_a^c],
 *          C = [w' x] + w w^T - |w|^2 I, f_a^c = int rho h N_a^T X_c dA,
 * and K_G = sum_k c_k K_G^(k) over six prestress patterns (stiffening.c).
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "../core/core.h"
#include "assembly.h"

void flapfe__rot_op_free(flapfe_rot_op *op) {
  flapfe__free(op->G), flapfe__free(op->Kwd), flapfe__free(op->Kww), flapfe__free(op->Kg), flapfe__free(op->F);
  flapfe__band_free(&op->Krot);
  memset(op, 0, sizeof *op);
}

int flapfe__rot_op_alloc(const flapfe_model *mo, flapfe_rot_op *op, int with_band) {
  const size_t nnz = mo->rot.nnz, n = mo->ndof;
  memset(op, 0, sizeof *op);
  op->G = flapfe__calloc(nnz, sizeof(double));
  op->Kwd = flapfe__calloc(nnz, sizeof(double));
  op->Kww = flapfe__calloc(nnz, sizeof(double));
  op->Kg = flapfe__calloc(nnz, sizeof(double));
  op->F = flapfe__calloc(n, sizeof(double));
  int bad = !op->G || !op->Kwd || !op->Kww || !op->Kg || !op->F;
  if (!bad && with_band) bad = flapfe__band_alloc(&op->Krot, n, mo->kd);
  if (bad) {
    flapfe__rot_op_free(op);
    return -1;
  }
  return 0;
}

void flapfe__rotating_free(flapfe_rotating *r) {
  for (int k = 0; k < FLAPFE_NBASIS; ++k) flapfe__free(r->basis[k]);
  for (int k = 0; k < FLAPFE_NLOAD; ++k) flapfe__free(r->load[k]);
  flapfe__rot_op_free(&r->op);
  memset(r, 0, sizeof *r);
  r->method = -1;
}

static int alloc_rotating(flapfe_model *mo) {
  flapfe_rotating *r = &mo->rot;
  if (r->op.F) return 0; /* already allocated: re-setup reuses storage */
  if (flapfe__pattern_build_full(mo)) return -1;
  const size_t nnz = mo->pat.ptr[mo->ndof], n = mo->ndof;
  r->nnz = nnz;
  int bad = 0;
  for (int k = 0; k < FLAPFE_NBASIS && !bad; ++k)
    bad = !(r->basis[k] = flapfe__calloc(nnz, sizeof(double)));
  for (int k = 0; k < FLAPFE_NLOAD && !bad; ++k)
    bad = !(r->load[k] = flapfe__calloc(n, sizeof(double)));
  if (!bad) bad = flapfe__rot_op_alloc(mo, &r->op, 1);
  if (bad) {
    flapfe__rotating_free(r); /* all or nothing: a later call starts afresh */
    return -1;
  }
  return 0;
}

/* S_ab blocks and the load vectors, element by element. */
static void assemble_inertia(flapfe_model *mo) {
  flapfe_rotating *r = &mo->rot;
  const flapfe_mesh *m = mo->mesh;
  for (int k = 0; k < 6; ++k) memset(r->basis[k], 0, r->nnz * sizeof(double));
  for (int k = 0; k < FLAPFE_NLOAD; ++k) memset(r->load[k], 0, mo->ndof * sizeof(double));
  size_t dof[24];
  flapfe_bfs_inertia in;
  double *const *B = r->basis;
  for (size_t e = 0; e < m->ne; ++e) {
    const size_t *c = m->conn + 4 * e;
    double a, b;
    flapfe__mesh_elem_size(m, e, &a, &b);
    flapfe__bfs_inertia_blocks(a, b, m->xy[2 * c[0]], m->xy[2 * c[0] + 1],
                              m->secs[m->sec[e]].rho_h, &mo->rule, &in);
    flapfe__model_elem_dofs(mo, e, dof);
    for (int k = 0; k < 4; ++k) {
      const int uk = 6 * k, vk = 6 * k + 1;
      for (int l = 0; l < 4; ++l) {
        const int ul = 6 * l, vl = 6 * l + 1;
        const double s = in.muu[k + 4 * l];
        B[FLAPFE_S_XX][flapfe__pattern_at(mo, e, uk, ul)] += s;
        B[FLAPFE_S_YY][flapfe__pattern_at(mo, e, vk, vl)] += s;
        B[FLAPFE_S_XY][flapfe__pattern_at(mo, e, uk, vl)] += s;
      }
      for (int g = 0; g < 16; ++g) {
        const int wg = flapfe__bfs_wdof(g);
        B[FLAPFE_S_XZ][flapfe__pattern_at(mo, e, uk, wg)] += in.muw[k + 4 * g];
        B[FLAPFE_S_YZ][flapfe__pattern_at(mo, e, vk, wg)] += in.muw[k + 4 * g];
      }
      for (int q = 0; q < 3; ++q) {
        r->load[3 * q + 0][dof[uk]] += in.fu[q][k];
        r->load[3 * q + 1][dof[vk]] += in.fu[q][k];
      }
    }
    flapfe__pattern_add_wblock(mo, e, B[FLAPFE_S_ZZ], in.mww);
    for (int f = 0; f < 16; ++f)
      for (int q = 0; q < 3; ++q) r->load[3 * q + 2][dof[flapfe__bfs_wdof(f)]] += in.fw[q][f];
  }
}

int flapfe_model_setup_rotation(flapfe_model *mo, flapfe_stiffening method) {
  static const char fn[] = "flapfe_model_setup_rotation";
  FLAPFE_CHECK_NULL(mo, "model");
  if (!mo->assembled)
    return flapfe__fail(FLAPFE_ESTATE, "%s: the model is not assembled", fn);
  if ((int)method < FLAPFE_STIFFENING_NONE || (int)method > FLAPFE_STIFFENING_MEMBRANE)
    return flapfe__fail(FLAPFE_EINVAL, "%s: unknown stiffening method %d", fn, (int)method);
  mo->rot.method = -1;
  if (alloc_rotating(mo))
    return flapfe__fail(FLAPFE_ENOMEM, "%s: cannot allocate the rotating-frame bases", fn);
  assemble_inertia(mo);
  int st = flapfe__stiffening_assemble(mo, (int)method);
  if (st) return st;
  /* the largest basis entry, for the overflow guard of the combination */
  mo->rot.bscale = 0.0;
  for (int k = 0; k < FLAPFE_NBASIS; ++k)
    for (size_t p = 0; p < mo->rot.nnz; ++p) mo->rot.bscale = fmax(mo->rot.bscale, fabs(mo->rot.basis[k][p]));
  for (int k = 0; k < FLAPFE_NLOAD; ++k)
    for (size_t i = 0; i < mo->ndof; ++i) mo->rot.bscale = fmax(mo->rot.bscale, fabs(mo->rot.load[k][i]));
  if (!isfinite(mo->rot.bscale))
    return flapfe__fail(FLAPFE_ENONFINITE, "%s: the rotating-frame bases are not finite", fn);
  mo->rot.method = (int)method;
  flapfe_rigid_state zero;
  memset(&zero, 0, sizeof zero);
  return flapfe__model_combine(mo, &zero, 1, fn);
}

int flapfe_model_set_state(flapfe_model *mo, const flapfe_rigid_state *s) {
  return flapfe__model_combine(mo, s, 1, "flapfe_model_set_state");
}

int flapfe__model_combine(flapfe_model *mo, const flapfe_rigid_state *s, int want_band,
                         const char *fn) {
  FLAPFE_CHECK_NULL(mo, "model");
  return flapfe__rot_op_combine(mo, &mo->rot.op, s, want_band, fn);
}

int flapfe__rot_op_combine(const flapfe_model *mo, flapfe_rot_op *op,
                          const flapfe_rigid_state *s, int want_band, const char *fn) {
  FLAPFE_CHECK_NULL(mo, "model");
  FLAPFE_CHECK_NULL(s, "state");
  const flapfe_rotating *r = &mo->rot;
  if (r->method < 0)
    return flapfe__fail(FLAPFE_ESTATE, "%s: call flapfe_model_setup_rotation first", fn);
  if (!flapfe__all_finite(s->omega, 3) || !flapfe__all_finite(s->omega_dot, 3) ||
      !flapfe__all_finite(s->a0, 3))
    return flapfe__fail(FLAPFE_ENONFINITE, "%s: the state is not finite", fn);
  const double *w = s->omega, *wd = s->omega_dot, *a0 = s->a0;
  const double w2 = w[0] * w[0] + w[1] * w[1] + w[2] * w[2];
  /* the combination multiplies the bases by w_a w_b, w'_a and a0_a: refuse
   * states whose products would overflow (|omega| ~ 1e154) before they do */
  double kmag = w2;
  for (int a = 0; a < 3; ++a) kmag = fmax(kmag, fmax(fabs(wd[a]), fabs(a0[a])));
  if (!isfinite(w2) || !isfinite(16.0 * kmag * r->bscale))
    return flapfe__fail(FLAPFE_ENONFINITE, "%s: the rigid state is too large for the rotating-frame "
                       "terms (|omega|^2 = %g, omega_dot and a0 up to %g)", fn, w2, kmag);
  op->w2 = w2;
  double *const *B = r->basis;
  const size_t *tr = mo->pat_tr;
  double kc[FLAPFE_NPRESTRESS];
  flapfe__prestress_coefficients(s, kc);
  for (size_t p = 0; p < r->nnz; ++p) {
    const size_t t = tr[p];
    const double xy = B[FLAPFE_S_XY][p], yx = B[FLAPFE_S_XY][t];
    const double xz = B[FLAPFE_S_XZ][p], zx = B[FLAPFE_S_XZ][t];
    const double yz = B[FLAPFE_S_YZ][p], zy = B[FLAPFE_S_YZ][t];
    const double sk1 = zy - yz, sk2 = xz - zx, sk3 = yx - xy;
    op->G[p] = 2.0 * (w[0] * sk1 + w[1] * sk2 + w[2] * sk3);
    op->Kwd[p] = wd[0] * sk1 + wd[1] * sk2 + wd[2] * sk3;
    op->Kww[p] = (w[0] * w[0] - w2) * B[FLAPFE_S_XX][p] + (w[1] * w[1] - w2) * B[FLAPFE_S_YY][p] +
                (w[2] * w[2] - w2) * B[FLAPFE_S_ZZ][p] + w[0] * w[1] * (xy + yx) +
                w[0] * w[2] * (xz + zx) + w[1] * w[2] * (yz + zy);
    double g = 0.0;
    for (int k = 0; k < FLAPFE_NPRESTRESS; ++k) g += kc[k] * B[FLAPFE_KG_P1 + k][p];
    op->Kg[p] = g;
  }
  /* K + K_G + K_ww into the lower band (free K: the penalty is added where
   * the host sees the matrix, flapfe_model_export_band). */
  op->band_valid = want_band && op->Krot.ab != NULL;
  if (op->band_valid) {
    flapfe__band_zero(&op->Krot);
    flapfe__model_band_scatter(mo, NULL, 1.0, 0.0, NULL, &op->Krot);
    for (size_t p = 0; p < r->nnz; ++p) {
      const size_t i = mo->pat_row[p], j = mo->pat.col[p];
      if (i >= j) *flapfe__band_at(&op->Krot, i, j) += op->Kww[p] + op->Kg[p];
    }
  }
  double coef[FLAPFE_NLOAD];
  flapfe__inertial_coefficients(s, coef);
  for (size_t i = 0; i < mo->ndof; ++i) {
    double f = 0.0;
    for (int k = 0; k < FLAPFE_NLOAD; ++k) f += coef[k] * r->load[k][i];
    op->F[i] = f;
  }
  return FLAPFE_OK;
}

void flapfe__inertial_coefficients(const flapfe_rigid_state *s, double coef[FLAPFE_NLOAD]) {
  /* F_in = -sum_a [a0_a f_a + C_ax f_a^x + C_ay f_a^y]. */
  const double *w = s->omega, *wd = s->omega_dot, *a0 = s->a0;
  const double w2 = w[0] * w[0] + w[1] * w[1] + w[2] * w[2];
  const double Wd[3][3] = {{0, -wd[2], wd[1]}, {wd[2], 0, -wd[0]}, {-wd[1], wd[0], 0}};
  for (int a = 0; a < 3; ++a) {
    coef[a] = -a0[a];
    for (int c = 0; c < 2; ++c)
      coef[3 * (c + 1) + a] = -(Wd[a][c] + w[a] * w[c] - (a == c ? w2 : 0.0));
  }
}

void flapfe__rotating_weights(const flapfe_rigid_state *s, int gyroscopic,
                             double wG[FLAPFE_NRB], double wK[FLAPFE_NRB]) {
  /* the combination of flapfe__model_combine written as weights of the
   * matrices S_xx, S_yy, S_zz, S_xy, S_xy^T, S_xz, S_xz^T, S_yz, S_yz^T and
   * the six K_G patterns */
  const double *w = s->omega, *wd = s->omega_dot;
  const double w2 = w[0] * w[0] + w[1] * w[1] + w[2] * w[2];
  const double g = gyroscopic ? 2.0 : 0.0;
  for (int k = 0; k < FLAPFE_NRB; ++k) wG[k] = wK[k] = 0.0;
  wG[FLAPFE_RB_XY] = -g * w[2], wG[FLAPFE_RB_YX] = g * w[2];
  wG[FLAPFE_RB_XZ] = g * w[1], wG[FLAPFE_RB_ZX] = -g * w[1];
  wG[FLAPFE_RB_YZ] = -g * w[0], wG[FLAPFE_RB_ZY] = g * w[0];
  wK[FLAPFE_RB_XY] = -wd[2], wK[FLAPFE_RB_YX] = wd[2];
  wK[FLAPFE_RB_XZ] = wd[1], wK[FLAPFE_RB_ZX] = -wd[1];
  wK[FLAPFE_RB_YZ] = -wd[0], wK[FLAPFE_RB_ZY] = wd[0];
  wK[FLAPFE_RB_XX] = w[0] * w[0] - w2;
  wK[FLAPFE_RB_YY] = w[1] * w[1] - w2;
  wK[FLAPFE_RB_ZZ] = w[2] * w[2] - w2;
  wK[FLAPFE_RB_XY] += w[0] * w[1], wK[FLAPFE_RB_YX] += w[0] * w[1];
  wK[FLAPFE_RB_XZ] += w[0] * w[2], wK[FLAPFE_RB_ZX] += w[0] * w[2];
  wK[FLAPFE_RB_YZ] += w[1] * w[2], wK[FLAPFE_RB_ZY] += w[1] * w[2];
  double kc[FLAPFE_NPRESTRESS];
  flapfe__prestress_coefficients(s, kc);
  for (int k = 0; k < FLAPFE_NPRESTRESS; ++k) wK[FLAPFE_RB_KG1 + k] = kc[k];
}

int flapfe_model_inertial_load(const flapfe_model *mo, double *f, size_t len) {
  static const char fn[] = "flapfe_model_inertial_load";
  FLAPFE_CHECK_NULL(mo, "model");
  FLAPFE_CHECK_NULL(f, "f");
  if (mo->rot.method < 0)
    return flapfe__fail(FLAPFE_ESTATE, "%s: call flapfe_model_setup_rotation first", fn);
  if (len < mo->ndof)
    return flapfe__fail(FLAPFE_EINVAL, "%s: len = %zu < %zu DOFs", fn, len, mo->ndof);
  memcpy(f, mo->rot.op.F, mo->ndof * sizeof(double));
  return FLAPFE_OK;
}
