/*
 * The rotating-frame matrices of the reduced-order model (doc/theory.md,
 * section 11, "The rotating frame"): the gyroscopic G and the rotating
 * stiffness K_G + K_ww + K_wd of a rigid state, as combinations of the
 * fifteen projected bases B_k with the weights of flapfe__rotating_weights,
 *   G = sum_k wG_k B_k,   K_rot = sum_k wK_k B_k.
 *
 * The step needs their top r x r blocks every step (the effective matrix
 * and the gyroscopic force), so those are kept in a form that costs about
 * half the products of the plain sum:
 *  - B_XX, B_YY, B_ZZ and the six K_G patterns are symmetric (projections of
 *    symmetric matrices): their upper triangles, packed;
 *  - each transposed pair (B_a, B_b = the projections of S_ab and S_ab^T,
 *    B_b = B_a^T) as its symmetric sum S = B_a + B_b and antisymmetric
 *    difference D = B_b - B_a, since w_a B_a + w_b B_b = s S + d D with
 *    s = (w_a + w_b) / 2, d = (w_b - w_a) / 2; the gyroscopic weights
 *    (w_b = -w_a) then need the three differences only.
 * Each packed base is symmetrised (antisymmetrised) when it is made, which
 * changes it by rounding only. The last six rows (the resultants, for the
 * root loads) are summed from the bases as they are.
 */
#include <math.h>
#include <string.h>

#include "../core/core.h"
#include "reduced_impl.h"

static const int pair_of[3][2] = {{FLAPFE_RB_XY, FLAPFE_RB_YX},
                                  {FLAPFE_RB_XZ, FLAPFE_RB_ZX},
                                  {FLAPFE_RB_YZ, FLAPFE_RB_ZY}};

/* Packed index of (i, j), i <= j (upper triangle, column by column), and of
 * (i, j), i < j (strict upper triangle). */
static size_t up(size_t i, size_t j) { return j * (j + 1) / 2 + i; }
static size_t sup(size_t i, size_t j) { return j * (j - 1) / 2 + i; }

/* The weights of the packed bases from the fifteen of the B_k: sym[12]
 * (XX, YY, ZZ, the three sums, the six K_G), anti[3] (the differences). */
static void packed_weights(const double w[FLAPFE_NRB], double sym[FLAPFE__RED_NSYM],
                           double anti[FLAPFE__RED_NANTI]) {
  for (int k = 0; k < 3; ++k) sym[k] = w[FLAPFE_RB_XX + k];
  for (int q = 0; q < 3; ++q) {
    const double a = w[pair_of[q][0]], b = w[pair_of[q][1]];
    sym[3 + q] = 0.5 * (a + b), anti[q] = 0.5 * (b - a);
  }
  for (int k = 0; k < 6; ++k) sym[6 + k] = w[FLAPFE_RB_KG1 + k];
}

int flapfe__reduced_rotating_make(flapfe_reduced *R) {
  const size_t r = R->r, m = R->m, np = r * (r + 1) / 2, na = r * (r - 1) / 2;
  if (!(R->Ps = flapfe__calloc(FLAPFE__RED_NSYM * np + 1, sizeof(double))) ||
      !(R->Pa = flapfe__calloc(FLAPFE__RED_NANTI * na + 1, sizeof(double))) ||
      !(R->psum = flapfe__calloc(np + na + 2, sizeof(double))))
    return -1;
  for (size_t j = 0; j < r; ++j)
    for (size_t i = 0; i <= j; ++i) {
      const size_t ij = i + j * m, ji = j + i * m;
      const double *b[FLAPFE__RED_NSYM];
      for (int k = 0; k < 3; ++k) b[k] = R->B[FLAPFE_RB_XX + k];
      for (int k = 0; k < 6; ++k) b[6 + k] = R->B[FLAPFE_RB_KG1 + k];
      for (int k = 0; k < FLAPFE__RED_NSYM; ++k) {
        double v;
        if (k >= 3 && k < 6) {
          const double *ba = R->B[pair_of[k - 3][0]], *bb = R->B[pair_of[k - 3][1]];
          v = 0.5 * ((ba[ij] + bb[ij]) + (ba[ji] + bb[ji]));
        } else {
          v = 0.5 * (b[k][ij] + b[k][ji]);
        }
        R->Ps[(size_t)k * np + up(i, j)] = v;
      }
      if (i == j) continue;
      for (int q = 0; q < FLAPFE__RED_NANTI; ++q) {
        const double *ba = R->B[pair_of[q][0]], *bb = R->B[pair_of[q][1]];
        R->Pa[(size_t)q * na + sup(i, j)] = 0.5 * ((bb[ij] - ba[ij]) - (bb[ji] - ba[ji]));
      }
    }
  return 0;
}

/* acc[0 .. len-1] = sum over the non-zero w[k] of w[k] P[k * len ...],
 * eight entries at a time in registers. */
static void weighted_sum(const double *P, size_t len, const double *w, int nb, double *acc) {
  const double *base[FLAPFE__RED_NSYM];
  double c[FLAPFE__RED_NSYM];
  int nz = 0;
  for (int k = 0; k < nb; ++k)
    if (w[k] != 0.0) base[nz] = P + (size_t)k * len, c[nz++] = w[k];
  size_t p = 0;
  for (; p + 8 <= len; p += 8) {
    double a[8] = {0};
    for (int k = 0; k < nz; ++k) {
      const double ck = c[k], *bk = base[k] + p;
      for (int i = 0; i < 8; ++i) a[i] += ck * bk[i];
    }
    for (int i = 0; i < 8; ++i) acc[p + (size_t)i] = a[i];
  }
  for (; p < len; ++p) {
    double a = 0.0;
    for (int k = 0; k < nz; ++k) a += c[k] * base[k][p];
    acc[p] = a;
  }
}

/* out (r x r) = base (r x r, NULL: 0) + the combination with the weights w
 * of the fifteen B_k. */
static void combine_packed(flapfe_reduced *R, const double w[FLAPFE_NRB], const double *base,
                           double *out) {
  const size_t r = R->r, np = r * (r + 1) / 2, na = r * (r - 1) / 2;
  double sym[FLAPFE__RED_NSYM], anti[FLAPFE__RED_NANTI];
  packed_weights(w, sym, anti);
  double *s = R->psum, *a = R->psum + np;
  weighted_sum(R->Ps, np, sym, FLAPFE__RED_NSYM, s);
  weighted_sum(R->Pa, na, anti, FLAPFE__RED_NANTI, a);
  for (size_t j = 0; j < r; ++j) {
    const double *sj = s + up(0, j), *aj = a + (j ? sup(0, j) : 0);
    for (size_t i = 0; i < j; ++i) {
      const double b1 = base ? base[i + j * r] : 0.0, b2 = base ? base[j + i * r] : 0.0;
      out[i + j * r] = b1 + sj[i] + aj[i];
      out[j + i * r] = b2 + sj[i] - aj[i];
    }
    out[j + j * r] = (base ? base[j + j * r] : 0.0) + sj[j];
  }
}

void flapfe__reduced_rotating_step(const flapfe_integrator *it, flapfe_reduced *R,
                                   const flapfe_rigid_state *s, double cf, double c1,
                                   const double *A0, int want_k) {
  const size_t rr = R->r * R->r;
  if (!it->kin) {
    memcpy(R->A, A0, rr * sizeof *A0);
    memset(R->Gr, 0, rr * sizeof *R->Gr);
    if (want_k) memset(R->Kr, 0, rr * sizeof *R->Kr);
    return;
  }
  double wG[FLAPFE_NRB], wK[FLAPFE_NRB], wA[FLAPFE_NRB];
  flapfe__rotating_weights(s, it->o.gyroscopic, wG, wK);
  for (int k = 0; k < FLAPFE_NRB; ++k) wA[k] = cf * (wK[k] + c1 * wG[k]);
  combine_packed(R, wA, A0, R->A);
  combine_packed(R, wG, NULL, R->Gr);
  if (want_k) combine_packed(R, wK, NULL, R->Kr);
}

void flapfe__reduced_rotating_state(const flapfe_integrator *it, flapfe_reduced *R,
                                    const flapfe_rigid_state *s) {
  const size_t rr = R->r * R->r;
  if (!it->kin) {
    memset(R->Gr, 0, rr * sizeof *R->Gr), memset(R->Kr, 0, rr * sizeof *R->Kr);
    return;
  }
  double wG[FLAPFE_NRB], wK[FLAPFE_NRB];
  flapfe__rotating_weights(s, it->o.gyroscopic, wG, wK);
  combine_packed(R, wG, NULL, R->Gr);
  combine_packed(R, wK, NULL, R->Kr);
}

void flapfe__reduced_rotating_bottom(const flapfe_integrator *it, flapfe_reduced *R,
                                     const flapfe_rigid_state *s) {
  const size_t r = R->r, m = R->m;
  for (size_t j = 0; j < r; ++j)
    for (size_t i = r; i < m; ++i) R->Gc[i + j * m] = R->Kv[i + j * m] = 0.0;
  if (!it->kin) return;
  double wG[FLAPFE_NRB], wK[FLAPFE_NRB];
  flapfe__rotating_weights(s, it->o.gyroscopic, wG, wK);
  for (int k = 0; k < FLAPFE_NRB; ++k) {
    const double *b = R->B[k], g = wG[k], c = wK[k];
    for (size_t j = 0; j < r; ++j) {
      const double *bc = b + j * m;
      double *gc = R->Gc + j * m, *kc = R->Kv + j * m;
      for (size_t i = r; i < m; ++i) gc[i] += g * bc[i], kc[i] += c * bc[i];
    }
  }
}
