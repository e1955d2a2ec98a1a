/*
 * The blade-element quasi-steady model (doc/theory.md, section 10.2): per
 * strip, at two Gauss points along the span (exact for the force and root
 * moment of a rigid wing in rotation, whose |U|^2 is quadratic in x):
 *  - air velocity relative to the pitch-axis point X_a = (x, y_a, w_a),
 *    U = U_B - omega x X_a - w_a' e_z, spanwise component removed; U_c, U_n
 *    its components along the deformed chord and normal; alpha =
 *    atan2(|U_n|, |U_c|);
 *  - the flow's leading edge: the edge the chordwise air velocity meets
 *    first, s = sign(U_c) (the geometric leading edge for U_c > 0), blended
 *    linearly in U_c / |U| within 15 degrees of alpha = 90 so that the loads
 *    stay continuous through stroke reversal; chordwise positions measured
 *    from it are y_m + s (d - 1/2) c, y_m the mid-chord;
 *  - translational: F_t = 1/2 rho C_N(alpha) |U|^2 c along the normal with
 *    the sign of U_n, at the centre of pressure d_cp behind the flow's
 *    leading edge; the chordwise part 1/2 rho C_T |U|^2 c (C_T = C_D cos
 *    alpha - C_L sin alpha) is reported, not applied (it does not bend a
 *    Kirchhoff plate);
 *  - rotational (Sane & Dickinson 2002): F_r = -pi rho |U| c omega_a
 *    (y_3/4 - y_a), omega_a = omega_x + the section's twist rate: the lift of
 *    the normal air velocity -omega_a (y_3/4 - y_a) that the pitch rotation
 *    induces at the three-quarter chord of the flow; at rotational_cop
 *    behind the flow's leading edge (mid-chord by default);
 *  - added mass (ideal fluid: minus the rate of change of the impulse
 *    m_a V_n, V_n the normal velocity of the plate relative to the air): a
 *    mass matrix (strips.c) for the elastic w'', the load of the rigid
 *    motion's d V_n / dt = a0_z + (omega x u_B)_z + omega_dot_x y -
 *    omega_dot_y x, and per strip the deformation's convective share
 *    m_hh (v_y' phi + v_y phi'), v_y = -u_B,y + omega_z x the chordwise
 *    velocity of the plate relative to the air.
 * The section's heave and pitch come from the best-fit plane of w over the
 * strip; the strip's force and moments become the load of a linear pressure
 * with the same resultants (strips.c).
 */
#include <math.h>
#include <stddef.h>
#include <stdlib.h>
#include <string.h>

#include "../core/core.h"
#include "aero_reduced.h"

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

/* The flow's side of the chord from the chordwise air velocity uc and the
 * speed: +1 when the air meets the geometric leading edge first, -1 the
 * trailing edge, linear in U_c / |U| within 15 degrees of alpha = 90 deg (a narrower
 * blend, 5 degrees, is so steep a function of the elastic twist that the
 * load iteration fails on the insect wing started abruptly without damping). */
static double flow_side(double uc, double speed) {
  static const double sin_blend = 0.25881904510252074; /* sin 15 deg */
  if (!(speed > 0.0)) return 0.0;
  const double r = uc / (speed * sin_blend);
  return r > 1.0 ? 1.0 : r < -1.0 ? -1.0 : r;
}

/* The section force F and moments My (about y = yc), Mx (about x = xc) of
 * strip k for its heave h, pitch ph and their rates (the physics of this
 * file, shared by the full-order and the reduced-order evaluations). */
int flapfe__be_strip(const flapfe_aero *a, const flapfe_lag_use *lu,
                    const flapfe_rigid_state *s, const double ub[3], size_t k,
                    const double hs[4], double out[3], double *strips, flapfe_aero_loads *L) {
  const unsigned terms = a->be.terms;
  const double zero3[3] = {0, 0, 0};
  const double *w = s ? s->omega : zero3, *wd = s ? s->omega_dot : zero3, *a0 = s ? s->a0 : zero3;
  const double rho = a->rho, ya = a->be.pitch_axis, gp = 0.5 / sqrt(3.0);
  const flapfe_strip *sp = &a->strips[k];
  const double c = sp->c, width = sp->x1 - sp->x0, xm = 0.5 * (sp->x0 + sp->x1);
  const double ymid = sp->yle + 0.5 * c;
  const double h = hs[0], ph = hs[1], hd = hs[2], phd = hs[3];
  const double nrm = sqrt(1.0 + ph * ph);
  const double n[3] = {0.0, -ph / nrm, 1.0 / nrm}, ec[3] = {0.0, 1.0 / nrm, ph / nrm};
  const double omega_a = w[0] + phd;
  /* the plate's chordwise velocity relative to the air, v_y = vy0 + omega_z
   * x, and its rate vy0' + omega_dot_z x (u_B' = -omega x u_B - a0) */
  const double mhh = 0.25 * FLAPFE_PI * rho * c * c;
  const double vy0 = -ub[1], vyd0 = a0[1] + (w[2] * ub[0] - w[0] * ub[2]);
  double F = 0.0, My = 0.0, Mx = 0.0, al_sum = 0.0, sp_sum = 0.0;
  for (int g = 0; g < 2; ++g) {
    const double x = xm + (g ? gp : -gp) * width, wg = 0.5 * width;
    const double Xa[3] = {x, ya, h + ph * (ya - sp->yc)};
    double wxX[3];
    cross(w, Xa, wxX);
    double U[3] = {0.0, ub[1] - wxX[1], ub[2] - wxX[2] - (hd + phd * (ya - sp->yc))};
    const double Un = U[1] * n[1] + U[2] * n[2], Uc = U[1] * ec[1] + U[2] * ec[2];
    const double U2 = Un * Un + Uc * Uc, speed = sqrt(U2);
    const double alpha = atan2(fabs(Un), fabs(Uc)), side = flow_side(Uc, speed);
    al_sum += alpha, sp_sum += speed;
    double Ft = 0.0, Ftan = 0.0, Fr = 0.0, Fm = 0.0, ycp = sp->yle;
    if (terms & FLAPFE_AERO_TRANSLATIONAL) {
      double cl, cd;
      const int st = flapfe__aero_coefficients(a, alpha, &cl, &cd);
      if (st) return st;
      /* cos and sin of alpha from the velocity components (no trigonometry) */
      const double ca = speed > 0.0 ? fabs(Uc) / speed : 1.0, sa = speed > 0.0 ? fabs(Un) / speed : 0.0;
      const double cn = cl * ca + cd * sa, ct = cd * ca - cl * sa;
      Ft = 0.5 * rho * cn * U2 * c * (Un >= 0.0 ? 1.0 : -1.0);
      if (lu && lu->lag) { /* Wagner: the circulation builds up over the semichords travelled */
        const size_t ch = 2 * k + (size_t)g;
        Ft = lu->wr ? flapfe__lag_channel(lu->wr, ch, lu->t, Ft, speed, 0.5 * c, lu->mode, lu->af)
                    : flapfe__lag_value(lu->lag, ch, lu->t, Ft, speed, 0.5 * c, lu->mode, lu->af,
                                        NULL);
      }
      Ftan = 0.5 * rho * ct * U2 * c * (Uc >= 0.0 ? 1.0 : -1.0);
      const double dcp = a->be.cop >= 0.0 ? a->be.cop : 0.82 * alpha / FLAPFE_PI + 0.05;
      ycp = ymid + side * (dcp - 0.5) * c;
    }
    const double yr = sp->yc + side * (a->be.rotational_cop - 0.5) * c;
    if (terms & FLAPFE_AERO_ROTATIONAL)
      Fr = -FLAPFE_PI * rho * speed * omega_a * c * (ymid + 0.25 * side * c - ya);
    if (terms & FLAPFE_AERO_ADDED_MASS) Fm = mhh * ((vyd0 + wd[2] * x) * ph + (vy0 + w[2] * x) * phd);
    F += wg * (Ft + Fr + Fm);
    My += wg * (Ft * (ycp - sp->yc) + Fr * (yr - sp->yc));
    Mx += wg * (Ft + Fr + Fm) * (x - sp->xc);
    if (L) {
      const double rt[3] = {x, ycp, 0.0}, rr[3] = {x, yr, 0.0}, rm[3] = {x, sp->yc, 0.0};
      double Fv[3];
      for (int d = 0; d < 3; ++d) Fv[d] = wg * Ft * n[d];
      add_force(L, rt, Fv);
      for (int d = 0; d < 3; ++d) L->term_force[0][d] += Fv[d];
      for (int d = 0; d < 3; ++d) Fv[d] = wg * Fr * n[d];
      add_force(L, rr, Fv);
      for (int d = 0; d < 3; ++d) L->term_force[1][d] += Fv[d];
      for (int d = 0; d < 3; ++d) Fv[d] = wg * Fm * n[d];
      add_force(L, rm, Fv);
      for (int d = 0; d < 3; ++d) L->term_force[2][d] += Fv[d];
      for (int d = 0; d < 3; ++d) Fv[d] = wg * Ftan * ec[d];
      add_force(L, rt, Fv);
      for (int d = 0; d < 3; ++d) L->term_force[0][d] += Fv[d], L->tangential[d] += Fv[d];
      /* the air's normal velocity relative to the chord point y is
       * U_n - omega_a (y - y_a): the wing moves at minus that */
      L->power -= wg * (Ft * (Un - omega_a * (ycp - ya)) + Fr * (Un - omega_a * (yr - ya)) +
                        Fm * (Un - omega_a * (sp->yc - ya)));
    }
  }
  out[0] = F, out[1] = My, out[2] = Mx;
  if (strips) {
    strips[4 * k] = sp->xc, strips[4 * k + 1] = 0.5 * al_sum;
    strips[4 * k + 2] = 0.5 * sp_sum, strips[4 * k + 3] = F / width;
  }
  return FLAPFE_OK;
}

int flapfe__be_eval(const flapfe_aero *a, const flapfe_lag_use *lu,
                   const flapfe_rigid_state *s, const double *q, const double *v, double *f,
                   double *strips, flapfe_aero_loads *L) {
  double ub[3];
  flapfe__aero_body_stream(a, s, ub);
  for (size_t k = 0; k < a->ns; ++k) {
    double hs[4], out[3];
    flapfe__strip_state(a, k, q, &hs[0], &hs[1]);
    flapfe__strip_state(a, k, v, &hs[2], &hs[3]);
    const int st = flapfe__be_strip(a, lu, s, ub, k, hs, out, strips, L);
    if (st) return st;
    if (f) flapfe__strip_load(a, k, out[0], out[1], out[2], f);
  }
  return FLAPFE_OK;
}

void flapfe__be_added_mass_coefficients(const flapfe_aero *a, const flapfe_rigid_state *s,
                                       double c[3]) {
  /* f = -int mu N_w^T dV_n/dt dA for the rigid motion, V_n = -u_B,z +
   * omega_x y - omega_y x the plate's normal velocity relative to the air:
   * dV_n/dt = a0_z + (omega x u_B)_z + omega_dot_x y - omega_dot_y x */
  const double *w = s->omega, *wd = s->omega_dot;
  double ub[3];
  flapfe__aero_body_stream(a, s, ub);
  c[0] = -(s->a0[2] + w[0] * ub[1] - w[1] * ub[0]), c[1] = wd[1], c[2] = -wd[0];
}

int flapfe__be_added_mass_eval(const flapfe_aero *a, const flapfe_rigid_state *s, double *f) {
  if (!s) return FLAPFE_OK;
  double c[3];
  flapfe__be_added_mass_coefficients(a, s, c);
  for (size_t i = 0; i < a->mo->ndof; ++i)
    f[i] += c[0] * a->g[0][i] + c[1] * a->g[1][i] + c[2] * a->g[2][i];
  return FLAPFE_OK;
}

/* ---- the strips projected on a reduced basis ---- */

typedef struct strip_proj {
  const flapfe_aero *a;
  size_t r, m, ns;
  double *rd;  /* 2 ns x r (ld 2 ns): row 2k strip k's heave read, 2k + 1 its pitch */
  double *ld3; /* per strip: W^T of the unit F, My, Mx loads (m each) */
} strip_proj;

static void strip_proj_free(void *self) {
  strip_proj *p = self;
  if (!p) return;
  flapfe__free(p->rd), flapfe__free(p->ld3);
  flapfe__free(p);
}

/* fr += the projected strip loads at the reduced state x, x'. The strips'
 * reads are made CHUNK strips at a time as column sums (a product the
 * compiler vectorises; a dot product per read is a reduction it does not). */
enum { CHUNK = 32 };

static int strip_proj_residual(const void *self, double t, const flapfe_rigid_state *s,
                               const double *x, const double *xd, double *fr) {
  const strip_proj *p = self;
  const size_t r = p->r, m = p->m, ld = 2 * p->ns;
  (void)t;
  double ub[3];
  flapfe__aero_body_stream(p->a, s, ub);
  for (size_t k0 = 0; k0 < p->ns; k0 += CHUNK) {
    const size_t nk = p->ns - k0 < CHUNK ? p->ns - k0 : CHUNK;
    double hq[2 * CHUNK] = {0}, hv[2 * CHUNK] = {0}; /* (heave, pitch) of q and of q' */
    for (size_t j = 0; j < r; ++j) {
      const double xj = x[j], vj = xd[j], *col = p->rd + j * ld + 2 * k0;
      for (size_t i = 0; i < 2 * nk; ++i) hq[i] += col[i] * xj, hv[i] += col[i] * vj;
    }
    for (size_t c = 0; c < nk; ++c) {
      const size_t k = k0 + c;
      const double hs[4] = {hq[2 * c], hq[2 * c + 1], hv[2 * c], hv[2 * c + 1]};
      double out[3];
      const int st = flapfe__be_strip(p->a, NULL, s, ub, k, hs, out, NULL, NULL);
      if (st) return st;
      const double *l0 = p->ld3 + 3 * k * m, *l1 = l0 + m, *l2 = l1 + m;
      for (size_t i = 0; i < m; ++i) fr[i] += out[0] * l0[i] + out[1] * l1[i] + out[2] * l2[i];
    }
  }
  return FLAPFE_OK;
}

/* each strip's heave and pitch reads of the basis, and the projected loads
 * of its unit force and moments */
static int be_project(const void *inst, const double *W, size_t n, size_t r, size_t m,
                      flapfe_reduced_load *out) {
  const flapfe_aero *a = ((const flapfe_aero_term *)inst)->a;
  const size_t ns = a->ns;
  strip_proj *p = flapfe__calloc(1, sizeof *p);
  double *f = flapfe__calloc(n, sizeof(double));
  if (!p || !f || !(p->rd = flapfe__calloc(ns, 2 * r * sizeof(double))) ||
      !(p->ld3 = flapfe__calloc(ns, 3 * m * sizeof(double)))) {
    flapfe__free(f);
    strip_proj_free(p);
    return flapfe__fail(FLAPFE_ENOMEM, "cannot allocate the reduced aerodynamic model");
  }
  p->a = a, p->r = r, p->m = m, p->ns = ns;
  for (size_t k = 0; k < ns; ++k) {
    for (size_t j = 0; j < r; ++j)
      flapfe__strip_state(a, k, W + j * n, &p->rd[j * 2 * ns + 2 * k],
                          &p->rd[j * 2 * ns + 2 * k + 1]);
    for (int c = 0; c < 3; ++c) {
      memset(f, 0, n * sizeof *f);
      flapfe__strip_load(a, k, c == 0, c == 1, c == 2, f);
      flapfe__project_columns(W, n, m, f, p->ld3 + (3 * k + (size_t)c) * m);
    }
  }
  flapfe__free(f);
  *out = (flapfe_reduced_load){strip_proj_residual, strip_proj_free, p};
  return FLAPFE_OK;
}

/* ---- the kind's table ---- */

static int am_coef(const flapfe_aero *a, const flapfe_rigid_state *s, double c[3]) {
  if (!s) return 0;
  flapfe__be_added_mass_coefficients(a, s, c);
  return 1;
}

static int be_residual(void *inst, const flapfe_load_ctx *c, double *f) {
  flapfe_aero_term *t = inst;
  const flapfe_lag_use lu = flapfe__aero_term_lag_use(t, c);
  return flapfe__be_eval(t->a, &lu, c->state, c->q, c->v, f, NULL, NULL);
}

static int am_residual(void *inst, const flapfe_load_ctx *c, double *f) {
  const flapfe_aero_term *t = inst;
  return flapfe__be_added_mass_eval(t->a, c->state, f);
}

static int am_project(const void *inst, const double *W, size_t n, size_t r, size_t m,
                      flapfe_reduced_load *out) {
  const flapfe_aero_term *t = inst;
  (void)r;
  return flapfe__aero_project_rigid(t->a, am_coef, W, n, m, out);
}

static const flapfe_load_ops be_ops = {be_residual, be_project, flapfe__aero_term_free, NULL, NULL};
/* with Wagner lag states: no projection (the reduced integrator refuses it) */
static const flapfe_load_ops be_lag_ops = {be_residual, NULL, flapfe__aero_term_free, NULL,
                                           &flapfe__aero_lag_states};
static const flapfe_load_ops am_ops = {am_residual, am_project, flapfe__aero_term_free, NULL, NULL};


/* the added mass (linear, with its mass matrix), then the strip forces
 * (state-dependent) */
static int be_terms(const flapfe_aero *a, flapfe_load_term *t, size_t cap, size_t *count) {
  size_t n = 0;
  int st = FLAPFE_OK;
  if (cap < 2) return flapfe__fail(FLAPFE_ERANGE, "too many load terms");
  if (a->be.terms & FLAPFE_AERO_ADDED_MASS) {
    if (!(st = flapfe__aero_term_new(a, &am_ops, 0, 0, &t[n]))) t[n++].M = a->Ma;
  }
  /* the lag channels: the translational force at each strip's two points */
  const int lag = a->wagner && (a->be.terms & FLAPFE_AERO_TRANSLATIONAL);
  /* the strips carry the translational and rotational forces and the added
   * mass's convective share: every blade element has them */
  if (!st &&
      !(st = flapfe__aero_term_new(a, lag ? &be_lag_ops : &be_ops, 1, lag ? 2 * a->ns : 0, &t[n])))
    ++n;
  if (st) {
    for (size_t k = 0; k < n; ++k) flapfe__aero_term_free(t[k].inst);
    return st;
  }
  *count = n;
  return FLAPFE_OK;
}

static int be_evaluate(const flapfe_aero *a, const flapfe_lag_use *lu, double t,
                       const flapfe_rigid_state *s, const double *q, const double *v,
                       const double *acc, double *fa, double *fm, double *strips,
                       flapfe_aero_loads *L) {
  (void)t;
  const int st = flapfe__be_eval(a, lu, s, q, v, fa, strips, L);
  if (!st && (a->be.terms & FLAPFE_AERO_ADDED_MASS)) {
    flapfe__be_added_mass_eval(a, s, fm);
    if (acc) flapfe__csr_gemv(&a->mo->pat, a->Ma, -1.0, acc, 1.0, fm);
  }
  return st;
}

/* each strip's unit force and moments, then the three rigid-motion vectors */
static size_t be_corrections(const flapfe_aero *a, double *F) {
  const size_t n = a->mo->ndof, ns = a->ns;
  size_t c = 0;
  for (size_t s = 0; s < ns; ++s)
    for (int k = 0; k < 3; ++k, ++c)
      if (F) flapfe__strip_load(a, s, k == 0, k == 1, k == 2, F + c * n);
  for (int k = 0; k < 3; ++k, ++c)
    if (F) memcpy(F + c * n, a->g[k], n * sizeof(double));
  return c;
}

static double be_pitch_axis(const flapfe_aero *a) { return a->be.pitch_axis; }

static const flapfe_aero_kind be_kind = {"blade element", be_terms, be_evaluate, 2,
                                         be_corrections, be_pitch_axis};

/* ---- creation ---- */

void flapfe_blade_element_options_init(flapfe_blade_element_options *o, size_t size) {
  const flapfe_blade_element_options d = FLAPFE_BLADE_ELEMENT_OPTIONS_INIT;
  flapfe__options_init(o, size, &d, sizeof d);
}

int flapfe_aero_create_blade_element(flapfe_model *mo, const flapfe_blade_element_options *opts,
                                     flapfe_aero **out) {
  static const char fn[] = "flapfe_aero_create_blade_element";
  FLAPFE_CHECK_NULL(out, "out");
  *out = NULL;
  FLAPFE_CHECK_NULL(mo, "model");
  flapfe_blade_element_options o = FLAPFE_BLADE_ELEMENT_OPTIONS_INIT;
  int st0 = flapfe__options_take(&o, sizeof o, opts,
                                offsetof(flapfe_blade_element_options, pitch_axis), fn, "opts");
  if (st0) return st0;
  if (o.fit != FLAPFE_FIT_DICKINSON && o.fit != FLAPFE_FIT_WANG && o.fit != FLAPFE_FIT_HOST)
    return flapfe__fail(FLAPFE_EINVAL, "%s: unknown fit %d", fn, o.fit);
  if (o.fit == FLAPFE_FIT_HOST && (!o.cl || !o.cd))
    return flapfe__fail(FLAPFE_EINVAL, "%s: FLAPFE_FIT_HOST needs both cl and cd callbacks", fn);
  if (o.terms == 0 || (o.terms & ~(unsigned)FLAPFE_AERO_ALL))
    return flapfe__fail(FLAPFE_EINVAL, "%s: terms = %u is not a non-empty set of "
                       "FLAPFE_AERO_* flags", fn, o.terms);
  if (!isfinite(o.pitch_axis) || !isfinite(o.cop) || o.cop >= 1.0)
    return flapfe__fail(FLAPFE_EINVAL, "%s: pitch_axis = %g, cop = %g (need finite, cop < 1)", fn,
                       o.pitch_axis, o.cop);
  if (o.wagner != 0 && o.wagner != 1)
    return flapfe__fail(FLAPFE_EINVAL, "%s: wagner = %d must be 0 or 1", fn, o.wagner);
  if (!(o.rotational_cop >= 0.0 && o.rotational_cop <= 1.0))
    return flapfe__fail(FLAPFE_EINVAL, "%s: rotational_cop = %g is not a chord fraction in [0, 1]",
                       fn, o.rotational_cop);
  if (o.n_edges == 1 || (o.n_edges && !o.edges))
    return flapfe__fail(FLAPFE_EINVAL, "%s: strip edges need n_edges >= 2 and an array", fn);
  for (size_t k = 0; k < o.n_edges; ++k)
    if (!isfinite(o.edges[k]) || (k && !(o.edges[k] > o.edges[k - 1])))
      return flapfe__fail(FLAPFE_EINVAL, "%s: strip edge %zu (%g) is not finite and ascending", fn,
                         k, o.edges[k]);
  flapfe_aero *a = NULL;
  int st = flapfe__aero_make(mo, &be_kind, o.rho_air, o.free_stream,
                            (o.terms & FLAPFE_AERO_ADDED_MASS) ? FLAPFE_AERO_MATS_MASS : 0, fn, &a);
  if (st) return st;
  a->be = o;
  a->wagner = o.wagner;
  st = flapfe__aero_set_directions(a, o.up, o.forward, fn);
  if (!st) st = flapfe__aero_build_strips(a, fn);
  a->be.edges = NULL, a->be.n_edges = 0; /* read once: the host's array is not kept */
  if (st) {
    flapfe_aero_free(a);
    return st;
  }
  *out = a;
  return FLAPFE_OK;
}

