/*
 * Aerodynamic models, private (doc/theory.md, section 10). Beside the
 * assembly layer: they use the model's mesh, numbering and pattern, and hand
 * the integrator load terms (src/assembly/load_term.h).
 */
#ifndef FLAPFE_AERO_IMPL_H
#define FLAPFE_AERO_IMPL_H

#include <stddef.h>

#include "../assembly/assembly.h"
#include "../assembly/load_term.h"
#include "flapfe/aero.h"

/* The smallest flapfe_aero_loads a host may pass: 0.6's, without lift and
 * thrust (0.7 added them at the end; CHANGELOG 0.7: 0.6 hosts keep working) */
#define FLAPFE__AERO_LOADS_V06 offsetof(flapfe_aero_loads, lift)

struct flapfe_aero;

/* wagner.c: Wagner lag channels (Jones' approximation, s in semichords).
 * Committed values: time t, states z (2 per channel), inputs u and speeds
 * sp of the last accepted state; the trial (tt, zt, ut, spt) is written by
 * every evaluation in a step. */
typedef struct flapfe_lag {
  size_t m;
  double t, tt;
  double *z, *zt, *u, *ut, *sp, *spt;
} flapfe_lag;

int flapfe__lag_alloc(flapfe_lag *l, size_t m); /* zeroed; -1 without memory */
void flapfe__lag_free(flapfe_lag *l);
/* Channel k's lagged value of the quasi-steady input u at time t and speed
 * |U| (semichord b): from the committed state (mode FLAPFE_LOAD_STEP; a
 * generalized-alpha balance point with af, load_term.h) or as settled
 * (FLAPFE_LOAD_SETTLED: u itself); out (may be NULL) receives the step end's
 * z1, z2, u, speed and time. _channel also writes them to the trial. */
double flapfe__lag_value(const flapfe_lag *l, size_t k, double t, double u, double speed,
                        double b, int mode, double af, double out[5]);
double flapfe__lag_channel(flapfe_lag *l, size_t k, double t, double u, double speed, double b,
                          int mode, double af);
/* The trial becomes the committed state. */
void flapfe__lag_commit(flapfe_lag *l);
/* Jones' two-exponential approximation of Wagner's function: phi(s) = 1 -
 * a_1 exp(-b_1 s) - a_2 exp(-b_2 s) (wagner.c). */
extern const double flapfe__jones_a[2], flapfe__jones_b[2];
/* Jones' indicial function phi(s). */
double flapfe__jones_phi(double s);

/* How an evaluation uses lag channels: lag NULL, the quasi-steady flow (no
 * lag); else read lag at time t in mode, and write the trial to wr if it is
 * not NULL (an integrator's step), or not (a report). */
typedef struct flapfe_lag_use {
  const flapfe_lag *lag;
  flapfe_lag *wr;
  double t;
  int mode;
  double af;
} flapfe_lag_use;

/* What one kind of aerodynamic model does, as a table: the quasi-steady
 * model (quasi_steady.c), the blade element (blade_element.c), host
 * pressure laws (pressure.c). The handle's shared code (aero.c) reaches a
 * kind only through its table, so no code switches on the kind. */
typedef struct flapfe_aero_kind {
  const char *name;
  /* An integrator's load terms: at most cap, each with its own instance. */
  int (*terms)(const struct flapfe_aero *a, flapfe_load_term *t, size_t cap, size_t *count);
  /* flapfe_aero_evaluate's load: fa += the strip part (with strips and L's
   * strip resultants), fm += the nodal part (constant matrices applied to
   * q, v, acc where given), both full length. */
  int (*evaluate)(const struct flapfe_aero *a, const flapfe_lag_use *lu, double t,
                  const flapfe_rigid_state *s, const double *q, const double *v,
                  const double *acc, double *fa, double *fm, double *strips,
                  flapfe_aero_loads *L);
  int nodal_slot; /* the term_force row of the nodal part's resultant */
  /* Load patterns for a reduced basis' static corrections: their count
   * (F NULL), or F (n x count, zeroed) filled. NULL: no corrections (the
   * kind is evaluated on the expanded state). */
  size_t (*corrections)(const struct flapfe_aero *a, double *F);
  /* The pitch axis y the strips' rotational terms are taken about; NULL if
   * the kind has none. */
  double (*pitch_axis)(const struct flapfe_aero *a);
} flapfe_aero_kind;

/* A spanwise strip: its elements, geometry and the integrals that turn a
 * section force and moments into a consistent plate load. */
typedef struct flapfe_strip {
  double x0, x1, xc;     /* edges and area centroid [m] */
  double area, yc;       /* area, centroid y */
  double Iy, Ix;         /* int (y - yc)^2 dA, int (x - xc)^2 dA */
  double yle, c;         /* leading edge, mean chord area / width */
  size_t first, count;   /* range in selem */
} flapfe_strip;

struct flapfe_aero {
  const flapfe_aero_kind *kind;
  flapfe_model *mo;
  double rho, Uinf[3], Umag;
  int wagner;            /* lag the circulatory load (wagner.c) */
  double bref;           /* the paper's model: the semichord of its lag (mean chord / 2) */
  double up[3], fwd[3];  /* unit directions of lift and thrust (fwd may be 0) */
  flapfe_blade_element_options be;
  size_t ns;
  flapfe_strip *strips;
  size_t *selem;         /* elements by strip */
  size_t *wdof;          /* 16 per element: global index of its w DOFs */
  double *phi;           /* 48 per element: int N_w {1, y - yc, x - xc} dA / {A, Iy, Ix} */
  double *Ma, *Ca, *Ka;  /* constant matrices on the pattern, or NULL */
  double *g[3];          /* rigid-motion load vectors int mu N_w {1, x, y} dA */
  flapfe_pressure_fn pfn;
  void *puser;
  flapfe_destroy_fn pdestroy;
};

/* coefficients.c: C_L, C_D of the handle's fit at alpha [rad]. */
int flapfe__aero_coefficients(const struct flapfe_aero *a, double alpha, double *cl, double *cd);

/* strips.c: strips, their integrals, and the added-mass density's matrix
 * and rigid-motion load vectors (blade element). */
int flapfe__aero_build_strips(struct flapfe_aero *a, const char *fn);

/* The section state of strip s from a DOF vector: heave h (mean w), pitch
 * phi (the chordwise slope of the best-fit plane). */
void flapfe__strip_state(const struct flapfe_aero *a, size_t s, const double *q, double *h,
                        double *phi);
/* f += F phi0 + My phi1 + Mx phi2 over the strip's elements: the load of a
 * pressure with resultant F and moments My about y = yc, Mx about x = xc. */
void flapfe__strip_load(const struct flapfe_aero *a, size_t s, double F, double My, double Mx,
                       double *f);

/* Each model's loads: f += load (q, v may be NULL: zero); loads (may be
 * NULL) accumulates resultants and power; strips (may be NULL) per strip. */
int flapfe__qs_eval(const struct flapfe_aero *a, const flapfe_rigid_state *s, double *f);
int flapfe__be_eval(const struct flapfe_aero *a, const flapfe_lag_use *lu,
                   const flapfe_rigid_state *s, const double *q, const double *v, double *f,
                   double *strips, flapfe_aero_loads *loads);
/* The section force and moments {F, My, Mx} of strip k for its state
 * hs = {h, phi, h', phi'} (ub: the free stream in body axes); strips and L as
 * for flapfe__be_eval. */
int flapfe__be_strip(const struct flapfe_aero *a, const flapfe_lag_use *lu,
                    const flapfe_rigid_state *s, const double ub[3], size_t k,
                    const double hs[4], double out[3], double *strips, flapfe_aero_loads *L);
/* The rigid-motion loads are sum_j c_j g_j: their coefficients. */
void flapfe__qs_coefficients(const struct flapfe_aero *a, const flapfe_rigid_state *s,
                            double c[3]);
void flapfe__be_added_mass_coefficients(const struct flapfe_aero *a, const flapfe_rigid_state *s,
                                       double c[3]);
int flapfe__be_added_mass_eval(const struct flapfe_aero *a, const flapfe_rigid_state *s,
                              double *f);
int flapfe__pressure_eval(const struct flapfe_aero *a, double t, const flapfe_rigid_state *s,
                         const double *q, const double *v, double *f);

/* The free stream relative to the body origin, in body axes: R^T U_inf - v0
 * (R and v0 of s; identity and 0 for s NULL). */
void flapfe__aero_body_stream(const struct flapfe_aero *a, const flapfe_rigid_state *s,
                             double ub[3]);

/* aero.c: a handle of a kind with its shared storage (matrices on the
 * pattern: FLAPFE_AERO_MATS_*), checked arguments; lift along inertial -Y,
 * thrust against the free stream. */
enum { FLAPFE_AERO_MATS_MASS = 1, FLAPFE_AERO_MATS_DAMPING_STIFFNESS = 2 };
/* Sets the lift and thrust directions (up non-zero, forward zero: against
 * the free stream); FLAPFE_EINVAL otherwise. */
int flapfe__aero_set_directions(struct flapfe_aero *a, const double up[3], const double fwd[3],
                               const char *fn);
int flapfe__aero_make(flapfe_model *mo, const flapfe_aero_kind *kind, double rho,
                     const double *uinf, int mats, const char *fn, flapfe_aero **out);
/* A term instance: the handle it reads and, with lag channels, their
 * states (this integrator's); destroy frees it. */
typedef struct flapfe_aero_term {
  const struct flapfe_aero *a;
  flapfe_lag lag; /* m = 0: none */
  double *work;   /* m scratch values with the lag channels */
} flapfe_aero_term;
int flapfe__aero_term_new(const struct flapfe_aero *a, const flapfe_load_ops *ops, int nonlinear,
                         size_t lag_channels, flapfe_load_term *t);
void flapfe__aero_term_free(void *inst);
/* The term states of an instance with lag channels (for its ops table). */
extern const flapfe_term_states flapfe__aero_lag_states;
/* The lag use of a term's evaluation in the integrator (writes its trial). */
flapfe_lag_use flapfe__aero_term_lag_use(flapfe_aero_term *t, const flapfe_load_ctx *c);
/* For the integrator's reports: the lag states of the handle's terms among
 * terms[0 .. n) (NULL if none), and the evaluation with them. */
const flapfe_lag *flapfe__aero_terms_lag(const struct flapfe_aero *a, const flapfe_load_term *terms,
                                       size_t n);
int flapfe__aero_evaluate_lagged(const struct flapfe_aero *a, const flapfe_lag *lag, double t,
                                const flapfe_rigid_state *s, const double *q, const double *v,
                                const double *acc, double *f, size_t len, double *strips,
                                flapfe_aero_loads *out);

/* For the integrator: does the handle belong to model; its load terms;
 * its static-correction patterns (0 if none); its pitch axis (1 if any). */
int flapfe__aero_check_model(const flapfe_aero *a, const flapfe_model *mo, const char *fn);
int flapfe__aero_has_matrices(const flapfe_aero *a);
int flapfe__aero_terms(const flapfe_aero *a, flapfe_load_term *terms, size_t cap,
                      size_t *count);
size_t flapfe__aero_corrections(const flapfe_aero *a, double *F);
int flapfe__aero_pitch_axis(const flapfe_aero *a, double *y);

#endif /* FLAPFE_AERO_IMPL_H */
