/*
 * The trial check's measures of a reduced state without expanding all of it
 * (doc/theory.md, "Time-step error and divergence"): a reduced step's state
 * is q = V x, and every measure the check keeps (the largest translation,
 * deflection and slope over the nodes, each panel's bulge ratio) is a
 * maximum over pieces of a seminorm of q. Split the nodes into groups of
 * GROUP consecutive positions: each group P with a
 * reference x_P at which it was last measured exactly has
 *   s_P(V x) <= s_P(V x_P) + sum_j |x_j - x_P,j| s_P(v_j),
 * the seminorms s_P(v_j) of the basis shapes made once. A group whose bound
 * stays within the run's maximum cannot raise it and is left alone; the
 * others are expanded (their rows of V only) and measured, and become their
 * own references. The panels' bulges are linear in x, each node's
 * w - (its panel's support plane) of every shape made once, so all of them
 * are evaluated exactly each step (a product of panel nodes x r). The result
 * is exact where it matters: the maxima raised, the divergence bound, the
 * controller's scale (max(trial, run)) are those of the whole expanded
 * state. Measured on the insect wing at 13 Hz (349 nodes, 11 groups): 0.85
 * groups a step and the panels' product at a third of the steps, against
 * the whole state at a third of the steps with one bound for the whole wing
 * (groups of 16: 1.6 of 22 a step, and 3 % slower; of 64: no faster).
 */
#include <cblas.h>
#include <math.h>
#include <string.h>

#include "../core/core.h"
#include "integrator_impl.h"

enum { GROUP = 32 }; /* node positions per group */

struct flapfe_range_bound {
  const double *V;   /* the basis, n x r (ld n), the stepper's */
  size_t n, r, ng, np;
  double *sg;        /* ng x 3 x r: each shape's translation, deflection, slope over group g */
  double *xg, *qg;   /* the groups' references (ng x r) and their measures (ng x 3) */
  unsigned char *gok; /* the reference is set */
  size_t nb;         /* panel nodes, all panels */
  double *Bp;        /* nb x r (ld nb): each panel node's bulge over its panel's thickness,
                        w - (the supports' plane), of each shape */
  double *sb;        /* r: each shape's largest |bulge| / h (the panels' seminorm) */
  double *xb, qb;    /* the panels' reference and its panel ratio */
  int bok;
  double *w;         /* n (>= nb): the rows expanded */
};

void flapfe__range_bound_free(flapfe_range_bound *b) {
  if (!b) return;
  flapfe__free(b->sg), flapfe__free(b->xg), flapfe__free(b->qg), flapfe__free(b->gok);
  flapfe__free(b->Bp), flapfe__free(b->sb), flapfe__free(b->xb), flapfe__free(b->w);
  flapfe__free(b);
}

/* Rows of the positions [p0, p1) of V x into w. */
static void expand_rows(const flapfe_range_bound *b, size_t p0, size_t p1, const double *x) {
  cblas_dgemv(CblasColMajor, CblasNoTrans, (int)(6 * (p1 - p0)), (int)b->r, 1.0, b->V + 6 * p0,
              (int)b->n, x, 1, 0.0, b->w + 6 * p0, 1);
}

int flapfe__range_bound_create(const flapfe_model *mo, const double *V, size_t n, size_t r,
                               flapfe_range_bound **out) {
  *out = NULL;
  flapfe_range_bound *b = flapfe__calloc(1, sizeof *b);
  if (!b) return -1;
  const flapfe_panels *P = &mo->panels;
  const size_t nn = mo->mesh->nn, ng = (nn + GROUP - 1) / GROUP, nb = P->ptr[P->n];
  b->V = V, b->n = n, b->r = r, b->ng = ng, b->nb = nb;
  if (!(b->sg = flapfe__calloc(3 * ng * r + 1, sizeof(double))) ||
      !(b->xg = flapfe__calloc(ng * r + 1, sizeof(double))) ||
      !(b->qg = flapfe__calloc(3 * ng + 1, sizeof(double))) ||
      !(b->gok = flapfe__calloc(ng + 1, 1)) ||
      !(b->Bp = flapfe__calloc(nb * r + 1, sizeof(double))) ||
      !(b->sb = flapfe__calloc(r, sizeof(double))) ||
      !(b->xb = flapfe__calloc(r, sizeof(double))) ||
      !(b->w = flapfe__calloc(n > nb ? n : nb, sizeof(double)))) {
    flapfe__range_bound_free(b);
    return -1;
  }
  for (size_t j = 0; j < r; ++j) {
    const double *v = V + j * n;
    for (size_t g = 0; g < ng; ++g) {
      const size_t p0 = g * GROUP, p1 = p0 + GROUP < nn ? p0 + GROUP : nn;
      double s3[3];
      flapfe__node_measures(v, p0, p1, s3);
      for (int k = 0; k < 3; ++k) b->sg[(3 * g + (size_t)k) * r + j] = s3[k];
    }
    for (size_t p = 0; p < P->n; ++p) flapfe__panel_bulges(mo, p, v, b->Bp + j * nb + P->ptr[p]);
    for (size_t i = 0; i < nb; ++i) b->sb[j] = fmax(b->sb[j], fabs(b->Bp[j * nb + i]));
  }
  *out = b;
  return 0;
}

/* B[k] = sum_j |x_j - xr_j| s[k r + j], k < 3 (summed in two halves, even
 * and odd j, which the compiler keeps in one vector register each). */
static void bound_of(const double *x, const double *xr, const double *s, size_t r, double B[3]) {
  double a0[2] = {0, 0}, a1[2] = {0, 0}, a2[2] = {0, 0};
  const double *s0 = s, *s1 = s + r, *s2 = s + 2 * r;
  size_t j = 0;
  for (; j + 2 <= r; j += 2)
    for (int u = 0; u < 2; ++u) {
      const double d = fabs(x[j + (size_t)u] - xr[j + (size_t)u]);
      a0[u] += d * s0[j + (size_t)u], a1[u] += d * s1[j + (size_t)u], a2[u] += d * s2[j + (size_t)u];
    }
  for (; j < r; ++j) {
    const double d = fabs(x[j] - xr[j]);
    a0[0] += d * s0[j], a1[0] += d * s1[j], a2[0] += d * s2[j];
  }
  B[0] = a0[0] + a0[1], B[1] = a1[0] + a1[1], B[2] = a2[0] + a2[1];
}

void flapfe__range_bound_check(flapfe_range_bound *b, const flapfe_model *mo, const double *x,
                               const flapfe_deflection_measures *run, double size_limit,
                               double *size, flapfe_deflection_measures *m) {
  const size_t r = b->r, nn = mo->mesh->nn;
  const double lim[3] = {size_limit, run->max_deflection, run->max_slope};
  double t = 0.0, wmax = run->max_deflection, slope = run->max_slope, pr = run->panel_ratio;
  for (size_t g = 0; g < b->ng; ++g) {
    double *xr = b->xg + g * r, *qr = b->qg + 3 * g;
    if (b->gok[g]) {
      double B[3];
      bound_of(x, xr, b->sg + 3 * g * r, r, B);
      if (qr[0] + B[0] <= lim[0] && qr[1] + B[1] <= lim[1] && qr[2] + B[2] <= lim[2]) continue;
    }
    const size_t p0 = g * GROUP, p1 = p0 + GROUP < nn ? p0 + GROUP : nn;
    expand_rows(b, p0, p1, x);
    flapfe__node_measures(b->w, p0, p1, qr);
    memcpy(xr, x, r * sizeof *x);
    b->gok[g] = 1;
    t = qr[0] > t || qr[0] != qr[0] ? qr[0] : t; /* a NaN wins */
    wmax = fmax(wmax, qr[1]), slope = fmax(slope, qr[2]);
  }
  /* the panels: every bulge exactly (a product of nb x r), unless the
   * panels' bound from their reference stays within the run's ratio */
  if (b->nb) {
    double B = 0.0;
    for (size_t j = 0; j < r; ++j) B += fabs(x[j] - b->xb[j]) * b->sb[j];
    if (!(b->bok && b->qb + B <= run->panel_ratio)) {
      cblas_dgemv(CblasColMajor, CblasNoTrans, (int)b->nb, (int)r, 1.0, b->Bp, (int)b->nb, x, 1,
                  0.0, b->w, 1);
      double q = 0.0;
      for (size_t i = 0; i < b->nb; ++i) {
        const double a = fabs(b->w[i]);
        q = a > q ? a : q;
      }
      b->qb = q, b->bok = 1;
      memcpy(b->xb, x, r * sizeof *x);
      pr = fmax(pr, q);
    }
  }
  *size = t;
  flapfe__deflection_finish(mo, wmax, slope, pr, m);
}
