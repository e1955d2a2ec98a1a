/*
 * insect_wing - the paper's second test case: an aluminium-framed Mylar wing
 * (data/wings/insect_wing.txt, 311 BFS elements) flapped in hover with
 * blade-element aerodynamics; its modes against the paper's Table 4 and the
 * root shear force and bending moment of its periodic cycle at flapping
 * frequencies from 3 to 13 Hz (the paper's Figs. 10-11), flexible and rigid,
 * split into rigid-body inertia, deformation and air; at 11.6 Hz the
 * harmonics of the root bending moment and each mode's share of it (Fig. 12).
 *
 * Kinematics (documented assumptions: the paper's Fig. 9 gives no values in
 * its text): flap theta = 30 deg sin(2 pi f t) about the chordwise root axis,
 * pitch beta = 30 deg cos(2 pi f t) about the spanwise axis (leading the flap
 * by 90 deg), ramped in over 2 cycles; structural damping 2 % at the first two
 * modes (Rayleigh); still air, Dickinson fit, pitch axis on the leading edge.
 * A frequency's cycle counts as periodic when its peak root loads change by
 * less than 0.5 % from the cycle before.
 *
 * Usage: insect_wing [--refine r] [--modes n] [--csv] [--reduced] [--freqs f1,f2,...]
 *                    [--aero blade-element|none] [--geometry linear|von-karman]
 *                    [--damping rayleigh|mass] [--rho-inf R] [--wagner] [--out DIR]
 *                    [--wing FILE]
 *   --geometry: the plate's kinematics (flapfe/model.h). von-karman (the
 *   default since 0.9: the main job's flapping is beyond the linear plate's
 *   range at every frequency): the membrane strains of the deflection, the
 *   stiffening from the plate's own in-plane field, the damping on its own
 *   strain rates; linear: small deflections, the centrifugal stiffening from
 *   the membrane prestress (FLAPFE_STIFFENING_MEMBRANE), the 0.8 default.
 *   --reduced is linear in the deformation: without --geometry it runs the
 *   linear plate (and says so).
 *   --damping: rayleigh (the default: 2 % at modes 1 and 2) or mass (2 % at mode
 *   1 from the mass-proportional part alone, none on the strain rates).
 *   --rho-inf R: generalized-alpha (Chung & Hulbert) with high-frequency
 *   dissipation rho_inf = R < 1; 1 (the default): Newmark's average acceleration.
 *   --wagner: the blade element's translational force lagged by Wagner's
 *   function (flapfe_blade_element_options.wagner; full order only).
 *   --csv prints mode,freq_hz,kind and exits; --reduced runs every frequency with
 *   the reduced-order integrator (flapfe/reduced.h) instead of the full-order
 *   one: the same outputs, about a hundred times faster. Exits non-zero on any
 *   failure.
 */
#define _POSIX_C_SOURCE 200809L

#include "example_util.h"
#include <time.h>

#define PI 3.14159265358979323846
#define MAXF 32
#define MAXM 20
#define SPC 400         /* steps per flapping cycle */
#define FRAMES 20       /* VTK frames of the animated cycle */
#define DETAIL_HZ 11.6  /* the frequency of the harmonic and modal analysis */

static const double FLAP = 30.0 * PI / 180.0, PITCH = 30.0 * PI / 180.0, ZETA = 0.02;
static const double PAPER[4] = {22.86, 34.05, 45.12, 75.92}; /* Table 4 */

/* What every frequency's job reads (the jobs run on threads): the model, with
 * its rotation set up, and the aerodynamic model are built once and shared,
 * since integrators only read them. */
typedef struct shared {
  const flapfe_mesh *mesh;
  const flapfe_model *mo;
  const flapfe_aero *ae;  /* NULL: no air */
  flapfe_mass_properties mp;
  int aero, reduced;
  int mass_damping;   /* 1: mass-proportional damping only (--damping mass) */
  double rho_inf;     /* < 1: generalized-alpha with this rho_inf (--rho-inf) */
  size_t m;           /* modes for the modal contributions */
  double f1, f2;      /* first two natural frequencies [Hz] */
  const double *Mphi; /* m mass-weighted modes, n each */
  double lam[MAXM], Lmy[MAXM];
  size_t n;
  const char *out;
} shared;

enum { R_T, R_FZ, R_MY, R_IFZ, R_IMY, R_EFZ, R_EMY, R_AFZ, R_AMY, R_RFZ, R_RMY, R_FLAP, R_N };

typedef struct job {
  double f;
  int st;
  char err[512];
  flapfe_cycle_peaks pk;
  double rigid[2], rigid_in[2], rigid_aero[2]; /* peaks of Fz, My of the rigid wing */
  double flap_peak;                            /* moment about the flap axis */
  double mean_lift;                            /* the rigid wing's, along the flap axis */
  flapfe_step_stats range;                     /* the run's largest deflection measures */
  double seconds;                              /* wall time of the run */
  double rec[SPC][R_N];
  double modal[SPC][MAXM];
} job;

typedef struct ctx {
  const shared *sh;
  job *jb;
  const flapfe_model *mo;
  const flapfe_aero *ae;
  flapfe_mass_properties mp;
  double *q, *f;
  int detail;
  double frame_t[FRAMES];
} ctx;

static void cross(const double a[3], const double b[3], double c[3]) {
  c[0] = a[1] * b[2] - a[2] * b[1], c[1] = a[2] * b[0] - a[0] * b[2], c[2] = a[0] * b[1] - a[1] * b[0];
}

/* Root loads of the rigid wing following the motion: its inertia
 * (-m (w' x c + w x (w x c)), -(J w' + w x J w) about the root) plus the air. */
static int rigid_loads(ctx *c, double t, const flapfe_rigid_state *s, double in[6], double ae[6],
                       double *lift) {
  const double *w = s->omega, *wd = s->omega_dot, *J = c->mp.inertia, *cm = c->mp.com;
  double a1[3], a2[3], a3[3], Jw[3], Jwd[3], wJw[3];
  cross(wd, cm, a1), cross(w, cm, a2), cross(w, a2, a3);
  for (int i = 0; i < 3; ++i) {
    Jw[i] = Jwd[i] = 0.0;
    for (int k = 0; k < 3; ++k) Jw[i] += J[i + 3 * k] * w[k], Jwd[i] += J[i + 3 * k] * wd[k];
  }
  cross(w, Jw, wJw);
  for (int i = 0; i < 3; ++i) in[i] = -c->mp.mass * (a1[i] + a3[i]), in[3 + i] = -(Jwd[i] + wJw[i]);
  for (int i = 0; i < 6; ++i) ae[i] = 0.0;
  *lift = 0.0;
  if (!c->ae) return FLAPFE_OK;
  flapfe_aero_loads al = FLAPFE_AERO_LOADS_INIT;
  const size_t n = c->sh->n;
  int st = flapfe_aero_evaluate(c->ae, t, s, NULL, NULL, NULL, c->f, n, NULL, &al);
  if (!st) st = flapfe_model_resultants(c->mo, c->f, NULL, ae);
  *lift = al.lift; /* along the flap axis: the stroke plane's normal */
  return st;
}

static int on_step(const flapfe_integrator *it, size_t cycle, size_t step, void *user) {
  ctx *c = user;
  job *jb = c->jb;
  const shared *sh = c->sh;
  (void)cycle;
  flapfe_root_loads L = FLAPFE_ROOT_LOADS_INIT;
  flapfe_rigid_state s;
  double in[6], ae[6], lift, inert[6];
  if (flapfe_integrator_root_loads(it, NULL, &L) || flapfe_integrator_rigid_state(it, &s)) return 1;
  const double t = flapfe_integrator_time(it);
  if (rigid_loads(c, t, &s, in, ae, &lift)) return 1;
  flapfe_loads_to_inertial(&s, L.total, inert);
  double *r = jb->rec[step - 1];
  r[R_T] = t, r[R_FZ] = L.total[2], r[R_MY] = L.total[4];
  r[R_IFZ] = L.inertial[2], r[R_IMY] = L.inertial[4], r[R_EFZ] = L.elastic[2];
  r[R_EMY] = L.elastic[4], r[R_AFZ] = L.aero[2], r[R_AMY] = L.aero[4];
  r[R_RFZ] = in[2] + ae[2], r[R_RMY] = in[4] + ae[4], r[R_FLAP] = inert[4];
  (void)lift;
  if (c->detail) {
    /* each mode's root bending moment lambda_i L_i eta_i (modal force
     * summation: the reaction of q = sum phi_i eta_i) */
    if (flapfe_integrator_state(it, c->q, NULL, NULL, sh->n)) return 1;
    for (size_t i = 0; i < sh->m; ++i) {
      double eta = 0.0;
      for (size_t k = 0; k < sh->n; ++k) eta += sh->Mphi[i * sh->n + k] * c->q[k];
      jb->modal[step - 1][i] = sh->lam[i] * sh->Lmy[i] * eta;
    }
    if (step % (SPC / FRAMES) == 0) {
      char path[1200];
      const size_t k = step / (SPC / FRAMES) - 1;
      snprintf(path, sizeof path, "%s/cycle_vtk/frame_%02zu.vtk", sh->out, k);
      if (flapfe_integrator_write_vtk(it, path)) return 1;
      c->frame_t[k] = t;
    }
  }
  return 0;
}

static int run_job(const shared *sh, job *jb) {
  ctx c;
  memset(&c, 0, sizeof c);
  c.sh = sh, c.jb = jb, c.detail = fabs(jb->f - DETAIL_HZ) < 1e-9;
  flapfe_kinematics *base = NULL, *kin = NULL;
  flapfe_integrator *it = NULL;
  const flapfe_harmonic h = {sizeof(flapfe_harmonic), jb->f, FLAP, 0.0, 0.0, PITCH, PI / 2, 0.0};
  flapfe_integrator_options io = FLAPFE_INTEGRATOR_OPTIONS_INIT;
  c.mo = sh->mo, c.ae = sh->ae, c.mp = sh->mp;
  int st = flapfe_kinematics_create_harmonic(&h, &base);
  if (!st) st = flapfe_kinematics_create_ramped(base, 2.0 / jb->f, &kin);
  if (!st) st = flapfe_rayleigh_from_ratios(sh->f1, ZETA, sh->f2, ZETA, &io.rayleigh_mass,
                                            &io.rayleigh_stiff);
  if (!st && sh->mass_damping) /* ZETA at mode 1 from the mass part alone: a = 4 pi f1 zeta */
    io.rayleigh_mass = 4.0 * PI * sh->f1 * ZETA, io.rayleigh_stiff = 0.0;
  if (sh->rho_inf < 1.0) io.scheme = FLAPFE_SCHEME_GENERALIZED_ALPHA, io.rho_inf = sh->rho_inf;
  if (!st)
    st = sh->reduced ? flapfe_integrator_create_reduced(c.mo, kin, c.ae, &io, NULL, &it)
                     : flapfe_integrator_create(c.mo, kin, c.ae, &io, &it);
  c.q = calloc(sh->n, sizeof *c.q), c.f = calloc(sh->n, sizeof *c.f);
  if (!st && (!c.q || !c.f)) st = FLAPFE_ENOMEM;
  if (!st) {
    flapfe_periodic_options po = FLAPFE_PERIODIC_OPTIONS_INIT;
    po.period = 1.0 / jb->f, po.steps_per_cycle = SPC, po.tol = 5e-3, po.min_cycles = 4;
    jb->pk.struct_size = sizeof jb->pk; /* an output struct: the library writes this much */
    struct timespec t0, t1;
    clock_gettime(CLOCK_MONOTONIC, &t0);
    st = flapfe_integrator_run_periodic(it, &po, on_step, &c, &jb->pk);
    clock_gettime(CLOCK_MONOTONIC, &t1);
    jb->seconds = (double)(t1.tv_sec - t0.tv_sec) + 1e-9 * (double)(t1.tv_nsec - t0.tv_nsec);
    jb->range.struct_size = sizeof jb->range;
    if (!st) st = flapfe_integrator_step_stats(it, &jb->range);
  }
  if (!st && c.detail) {
    char path[1200];
    const char *files[FRAMES];
    char names[FRAMES][32];
    for (size_t k = 0; k < FRAMES; ++k) {
      snprintf(names[k], sizeof names[k], "cycle_vtk/frame_%02zu.vtk", k);
      files[k] = names[k];
    }
    snprintf(path, sizeof path, "%s/cycle.pvd", sh->out);
    st = flapfe_write_pvd(FRAMES, c.frame_t, files, path);
  }
  if (!st) { /* the rigid wing over the same (periodic) cycle */
    for (size_t s = 0; s < SPC; ++s) {
      flapfe_rigid_state rs;
      double in[6], ae[6], lift;
      const double t = jb->rec[s][R_T];
      if ((st = flapfe_kinematics_eval(kin, t, &rs)) || (st = rigid_loads(&c, t, &rs, in, ae, &lift)))
        break;
      const double tot[2] = {in[2] + ae[2], in[4] + ae[4]};
      for (int k = 0; k < 2; ++k) {
        jb->rigid[k] = fmax(jb->rigid[k], fabs(tot[k]));
        jb->rigid_in[k] = fmax(jb->rigid_in[k], fabs(in[2 + 2 * k]));
        jb->rigid_aero[k] = fmax(jb->rigid_aero[k], fabs(ae[2 + 2 * k]));
      }
      jb->mean_lift += lift / SPC;
      jb->flap_peak = fmax(jb->flap_peak, fabs(jb->rec[s][R_FLAP]));
    }
  }
  if (st) snprintf(jb->err, sizeof jb->err, "%s: %s", flapfe_strerror(st), flapfe_last_error());
  free(c.q), free(c.f);
  flapfe_integrator_free(it);
  flapfe_kinematics_free(kin);
  flapfe_kinematics_free(base);
  return jb->st = st;
}

typedef struct sweep_ctx {
  const shared *sh;
  const double *freqs;
} sweep_ctx;

/* One frequency of the sweep (flapfe_sweep_run hands each to a thread). */
static int sweep_case(size_t k, void *result, void *user) {
  const sweep_ctx *sc = user;
  job *jb = result;
  jb->f = sc->freqs[k];
  return run_job(sc->sh, jb);
}

static int parse_freqs(const char *s, double *f, size_t *n) {
  *n = 0;
  const char *p = s;
  while (*p) {
    char *end;
    errno = 0;
    const double v = strtod(p, &end);
    if (end == p || errno || !(v > 0) || v > 1000 || *n == MAXF) return 0;
    f[(*n)++] = v;
    if (*end == ',') {
      if (!end[1]) return 0;
      p = end + 1;
    } else if (*end) {
      return 0;
    } else {
      p = end;
    }
  }
  return *n > 0;
}

static void usage(FILE *to) {
  fputs("usage: insect_wing [options]\n"
        "The paper's insect wing flapped in hover: its modes against the paper's Table 4,\n"
        "the root loads of its periodic cycle at each frequency, flexible and rigid.\n"
        "  --freqs F1,F2,...  flapping frequencies [Hz] (3,5,7,9.07,10,11.6,13)\n"
        "  --geometry G       von-karman (large deflections: membrane action) or linear\n"
        "                     (small deflections, membrane stiffening) (von-karman)\n"
        "  --reduced          the reduced-order integrator (about a hundred times faster;\n"
        "                     linear plate only: the default geometry becomes linear)\n"
        "  --aero A           blade-element or none (blade-element)\n"
        "  --damping D        rayleigh (2 % at modes 1 and 2) or mass (2 % at mode 1 from\n"
        "                     the mass-proportional part alone) (rayleigh)\n"
        "  --rho-inf R        generalized-alpha with rho_inf R in [0, 1) (high-frequency\n"
        "                     dissipation); 1: Newmark's average acceleration (1)\n"
        "  --wagner           the translational force lagged by Wagner's function (full\n"
        "                     order only; off: quasi-steady, recommended for the fits)\n"
        "  --refine R         each wing cell split R x R, 1..8 (1)\n"
        "  --modes N          modes for the modal analysis and shares, 4..20 (6)\n"
        "  --wing FILE        the wing grid file (the source tree's insect_wing.txt)\n"
        "  --out DIR          output folder (results/insect_wing)\n"
        "  --csv              print mode,freq_hz,kind and exit\n", to);
}

static FILE *open_out(const char *dir, const char *name) {
  char path[1200];
  snprintf(path, sizeof path, "%s/%s", dir, name);
  FILE *fp = fopen(path, "w");
  if (!fp) fprintf(stderr, "insect_wing: cannot write %s\n", path);
  return fp;
}

int main(int argc, char **argv) {
  unsigned refine = 1;
  size_t nmodes = 6, nf = 7;
  int csv = 0, aero = 1, reduced = 0, wagner = 0, mass_damping = 0;
  double rho_inf = 1.0;
  flapfe_geometry geometry = FLAPFE_GEOMETRY_VON_KARMAN;
  int geometry_given = 0;
  double freqs[MAXF] = {3, 5, 7, 9.07, 10, 11.6, 13};
  const char *out = "results/insect_wing", *wing = FLAPFE_DATA_DIR "/wings/insect_wing.txt";
  if (ex_wants_help(argc, argv)) {
    usage(stdout);
    return 0;
  }
  for (int i = 1; i < argc; ++i) {
    const char *o = argv[i];
    if (!strcmp(o, "--csv")) { csv = 1; continue; }
    if (!strcmp(o, "--reduced")) { reduced = 1; continue; }
    if (!strcmp(o, "--wagner")) { wagner = 1; continue; }
    if (i + 1 >= argc) return ex_bad("insect_wing", argc, argv, i);
    const char *v = argv[++i];
    double d;
    if (!strcmp(o, "--refine")) {
      if (!ex_number(v, &d) || d < 1 || d > 8 || d != floor(d))
        return ex_bad_range("insect_wing", o, v, "an integer 1..8");
      refine = (unsigned)d;
    } else if (!strcmp(o, "--modes")) {
      if (!ex_number(v, &d) || d < 4 || d > MAXM || d != floor(d))
        return ex_bad_range("insect_wing", o, v, "an integer 4..20");
      nmodes = (size_t)d;
    } else if (!strcmp(o, "--freqs")) {
      if (!parse_freqs(v, freqs, &nf)) return ex_bad("insect_wing", argc, argv, i - 1);
    } else if (!strcmp(o, "--aero")) {
      if (!strcmp(v, "blade-element")) aero = 1;
      else if (!strcmp(v, "none")) aero = 0;
      else return ex_bad("insect_wing", argc, argv, i - 1);
    } else if (!strcmp(o, "--geometry")) {
      if (!strcmp(v, "linear")) geometry = FLAPFE_GEOMETRY_LINEAR;
      else if (!strcmp(v, "von-karman")) geometry = FLAPFE_GEOMETRY_VON_KARMAN;
      else return ex_bad("insect_wing", argc, argv, i - 1);
      geometry_given = 1;
    } else if (!strcmp(o, "--rho-inf")) {
      if (!ex_number(v, &d) || !(d >= 0.0 && d <= 1.0))
        return ex_bad_range("insect_wing", o, v, "a number in [0, 1]");
      rho_inf = d;
    } else if (!strcmp(o, "--damping")) {
      if (!strcmp(v, "rayleigh")) mass_damping = 0;
      else if (!strcmp(v, "mass")) mass_damping = 1;
      else return ex_bad("insect_wing", argc, argv, i - 1);
    } else if (!strcmp(o, "--out")) {
      out = v;
    } else if (!strcmp(o, "--wing")) {
      wing = v;
    } else {
      return ex_bad("insect_wing", argc, argv, i - 1);
    }
  }
  flapfe_mesh *mesh = NULL;
  flapfe_model *mo = NULL;
  flapfe_modal *md = NULL;
  flapfe_wing_info info;
  flapfe_modal_options mopt = FLAPFE_MODAL_OPTIONS_INIT;
  mopt.n_modes = nmodes;
  if (reduced && !geometry_given) geometry = FLAPFE_GEOMETRY_LINEAR; /* printed below */
  if (reduced && geometry != FLAPFE_GEOMETRY_LINEAR) {
    fprintf(stderr, "insect_wing: --reduced is linear in the deformation; --geometry von-karman "
            "needs the full order\n");
    return 2;
  }
  if (reduced && wagner) {
    fprintf(stderr, "insect_wing: --reduced does not carry Wagner's lag states; --wagner needs "
            "the full order\n");
    return 2;
  }
  flapfe_model_options mo_opts = FLAPFE_MODEL_OPTIONS_INIT;
  mo_opts.geometry = geometry;
  int st = flapfe_wing_read(wing, refine, NULL, 0, &mesh, &info);
  if (!st) st = flapfe_model_create(mesh, &mo_opts, &mo);
  if (!st) st = flapfe_model_assemble(mo);
  if (!st) st = flapfe_modal_create(mo, &mopt, &md);
  if (!st) st = flapfe_modal_solve(md);
  if (st) {
    fprintf(stderr, "insect_wing: %s: %s\n", flapfe_strerror(st), flapfe_last_error());
    flapfe_modal_free(md), flapfe_model_free(mo), flapfe_mesh_free(mesh);
    return 1;
  }
  const size_t n = flapfe_model_dof_count(mo);
  double hz[MAXM];
  const char *kind[MAXM];
  for (size_t i = 0; i < nmodes; ++i) {
    flapfe_mode_kind k;
    flapfe_modal_frequency(md, i, &hz[i]);
    flapfe_modal_kind(md, i, &k, NULL);
    kind[i] = flapfe_mode_kind_name(k);
  }
  if (csv) {
    puts("mode,freq_hz,kind");
    for (size_t i = 0; i < nmodes; ++i) printf("%zu,%.6g,%s\n", i + 1, hz[i], kind[i]);
    flapfe_modal_free(md), flapfe_model_free(mo), flapfe_mesh_free(mesh);
    return 0;
  }
  /* the animated cycle only where it is computed: at DETAIL_HZ */
  int detail = 0;
  for (size_t k = 0; k < nf; ++k) detail |= fabs(freqs[k] - DETAIL_HZ) < 1e-9;
  char sub[1100];
  snprintf(sub, sizeof sub, detail ? "%s/cycle_vtk" : "%s", out);
  if (ex_mkdirs(sub)) {
    fprintf(stderr, "insect_wing: cannot create %s\n", sub);
    return 1;
  }
  /* the model the jobs share: its rotation set up (the modes above are at
   * rest), its mass properties, and the air */
  flapfe_mass_properties mp;
  flapfe_aero *ae = NULL;
  st = flapfe_model_setup_rotation(mo, geometry == FLAPFE_GEOMETRY_LINEAR ? FLAPFE_STIFFENING_MEMBRANE
                                                                         : FLAPFE_STIFFENING_NONE);
  if (!st) st = flapfe_model_mass_properties(mo, NULL, &mp);
  flapfe_blade_element_options beo = FLAPFE_BLADE_ELEMENT_OPTIONS_INIT;
  beo.wagner = wagner;
  if (!st && aero) st = flapfe_aero_create_blade_element(mo, &beo, &ae);
  if (st) {
    fprintf(stderr, "insect_wing: %s: %s\n", flapfe_strerror(st), flapfe_last_error());
    flapfe_modal_free(md), flapfe_model_free(mo), flapfe_mesh_free(mesh);
    return 1;
  }
  printf("Insect-like wing (%s): %zu cells (%zu %s, %zu %s), refine %u: %zu elements, %zu DOF\n",
         wing, info.cells, info.code_cells[0], info.names[0], info.code_cells[1], info.names[1],
         refine, flapfe_mesh_element_count(mesh), n);
  printf("plate: %s%s\n", geometry == FLAPFE_GEOMETRY_LINEAR
                              ? "linear (membrane prestress stiffening)"
                              : "von Karman (stiffening from its own in-plane field, damping on its "
                                "own strain rates)",
         reduced && !geometry_given ? "; the reduced order's plate (--geometry linear implied)" : "");
  printf("damping: %s; %s\n", mass_damping ? "mass-proportional, 2 % at mode 1"
                                            : "Rayleigh, 2 % at modes 1 and 2",
         rho_inf < 1.0 ? "generalized-alpha" : "Newmark (average acceleration)");
  printf("mass %.4f g, centre of mass (%.2f, %.2f) mm\n\n", mp.mass * 1e3, mp.com[0] * 1e3,
         mp.com[1] * 1e3);
  /* modes: the paper's Table 4 beside ours; its third mode (45.12 Hz, a
   * bending mode of the paper's own wing) has no counterpart in the stand-in,
   * whose third mode is a Mylar panel mode */
  shared sh = {mesh, mo, ae, mp, aero, reduced, mass_damping, rho_inf, nmodes, hz[0], hz[1],
               NULL, {0}, {0}, n, out};
  double *Mphi = calloc(nmodes * n, sizeof *Mphi), *phi = calloc(n, sizeof *phi);
  double *rig = calloc(n, sizeof *rig);
  FILE *fm = open_out(out, "modes.csv");
  if (!Mphi || !phi || !rig || !fm) return 1;
  fputs("mode,freq_hz,kind,paper_hz,eff_mass_z_pct\n", fm);
  printf("%4s %10s  %-24s %10s %8s %12s\n", "mode", "f [Hz]", "kind", "paper", "diff", "eff. mass z");
  int paper_row[MAXM];
  for (size_t i = 0, pr = 0; i < nmodes; ++i) {
    double meff[6];
    flapfe_modal_effective_mass(md, i, NULL, meff);
    flapfe_modal_shape(md, i, phi, n);
    flapfe_model_matvec(mo, FLAPFE_MATRIX_MASS, phi, Mphi + i * n);
    double lam;
    flapfe_modal_eigenvalue(md, i, &lam);
    sh.lam[i] = lam;
    /* L_i: the mode's participation in the rotation about y (w = -x, w_x = -1) */
    double r6[6];
    flapfe_model_resultants(mo, Mphi + i * n, NULL, r6);
    sh.Lmy[i] = r6[4];
    paper_row[i] = -1;
    if (strncmp(kind[i], "panel", 5) != 0 && pr < 4) {
      if (pr == 2) pr = 3; /* the paper's third mode has no counterpart */
      paper_row[i] = (int)pr++;
    }
    const double ref = paper_row[i] >= 0 ? PAPER[paper_row[i]] : NAN;
    printf("%4zu %10.3f  %-24s ", i + 1, hz[i], kind[i]);
    if (paper_row[i] >= 0) printf("%10.2f %7.2f%%", ref, 100 * (hz[i] / ref - 1));
    else printf("%10s %8s", "-", "");
    printf(" %11.1f%%\n", 100 * meff[2] / mp.mass);
    fprintf(fm, "%zu,%.6g,%s,%.6g,%.4g\n", i + 1, hz[i], kind[i], ref, 100 * meff[2] / mp.mass);
  }
  fclose(fm);
  printf("(paper Table 4: 22.86, 34.05, 45.12, 75.92 Hz; its 45.12 Hz bending mode has no\n"
         " counterpart in the stand-in, whose Mylar panels have local modes of their own)\n\n");
  snprintf(sub, sizeof sub, "%s/modes.vtk", out);
  if (flapfe_modal_write_vtk(md, sub)) return 1;
  sh.Mphi = Mphi;
  /* the sweep, two threads (independent handles on the shared mesh) */
  job *jobs = calloc(nf, sizeof *jobs);
  if (!jobs) return 1;
  const sweep_ctx sc = {&sh, freqs};
  size_t failed = nf;
  const int sst = flapfe_sweep_run(nf, 2, sweep_case, jobs, sizeof *jobs, (void *)&sc, &failed);
  const int fail = sst != FLAPFE_OK;
  if (fail)
    fprintf(stderr, "insect_wing: %g Hz: %s\n", freqs[failed], jobs[failed].err[0] ?
            jobs[failed].err : flapfe_last_error());
  FILE *fs = open_out(out, "sweep.csv");
  if (fail || !fs) return 1;
  fputs("freq_hz,cycles,change,Fz_flex,My_flex,Fz_inertial,My_inertial,Fz_elastic,My_elastic,"
        "Fz_aero,My_aero,Fz_rigid,My_rigid,Fz_rigid_aero,My_rigid_aero,flap_moment,mean_lift,"
        "mean_lift_rigid\n", fs);
  printf("Periodic cycle, peak root loads (body axes about the root; rigid = the same motion, no "
         "deformation):\n");
  printf("%7s %6s | %9s %9s %9s %9s | %9s %9s %9s %9s | %9s %9s\n", "f [Hz]", "cycles",
         "Fz [mN]", "inertia", "deform.", "air", "My [mNm]", "inertia", "deform.", "air",
         "Fz rigid", "My rigid");
  for (size_t k = 0; k < nf; ++k) {
    const job *j = &jobs[k];
    const flapfe_cycle_peaks *p = &j->pk;
    fprintf(fs, "%g,%zu,%.4g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,"
            "%.6g\n", j->f, p->cycles, p->change, p->total[2], p->total[4], p->inertial[2],
            p->inertial[4], p->elastic[2], p->elastic[4], p->aero[2], p->aero[4], j->rigid[0],
            j->rigid[1], j->rigid_aero[0], j->rigid_aero[1], j->flap_peak, p->mean_lift,
            j->mean_lift);
    printf("%7.2f %6zu | %9.2f %9.2f %9.2f %9.2f | %9.3f %9.3f %9.3f %9.3f | %9.2f %9.3f\n",
           j->f, p->cycles, 1e3 * p->total[2], 1e3 * p->inertial[2], 1e3 * p->elastic[2],
           1e3 * p->aero[2], 1e3 * p->total[4], 1e3 * p->inertial[4], 1e3 * p->elastic[4],
           1e3 * p->aero[4], 1e3 * j->rigid[0], 1e3 * j->rigid[1]);
  }
  fclose(fs);
  if (sh.ae) {
    const double weight = 9.81 * mp.mass;
    printf("\nMean lift over the cycle, along the flap axis (the stroke plane's normal), against "
           "the wing's weight %.3f mN:\n%7s | %10s %8s | %10s %8s\n", 1e3 * weight, "f [Hz]",
           "flex [mN]", "/weight", "rigid [mN]", "/weight");
    for (size_t k = 0; k < nf; ++k)
      printf("%7.2f | %10.2f %8.1f | %10.2f %8.1f\n", jobs[k].f, 1e3 * jobs[k].pk.mean_lift,
             jobs[k].pk.mean_lift / weight, 1e3 * jobs[k].mean_lift, jobs[k].mean_lift / weight);
  }
  /* the range of validity of each run's periodic cycle (flapfe_cycle_peaks:
   * the cycle's own states) and of the whole run (the step statistics, ramp
   * and transient included), against the linear plate's range and against
   * the model's own geometry's (flapfe_deflection_measures) */
  FILE *fr = open_out(out, "range.csv");
  if (!fr) return 1;
  fputs("freq_hz,max_slope_rad,tip_deflection_over_span,panel_bulge_over_thickness,"
        "linear_range_exceeded,run_seconds,cycle_max_slope_rad,cycle_deflection_over_span,"
        "cycle_panel_bulge_over_thickness,cycle_linear_range_exceeded,"
        "cycle_model_range_exceeded\n", fr);
  printf("\nRange of validity of the periodic cycle (the run's largest, ramp included, in "
         "range.csv): slope [rad],\ndeflection / span, panel bulge / thickness; linear plate "
         "theory ~1 %% while slope <= %.2f and bulge <= %.2f,\nthe von Karman plate while "
         "slope <= %.2f (flapfe_deflection_measures):\n",
         FLAPFE_LINEAR_SLOPE, FLAPFE_LINEAR_PANEL, FLAPFE_VONKARMAN_SLOPE);
  printf("%7s | %9s %10s %10s | %6s | %9s | %8s\n", "f [Hz]", "slope", "defl/span", "bulge/h",
         "linear", geometry == FLAPFE_GEOMETRY_LINEAR ? "(same)" : "von Karman", "run [s]");
  for (size_t k = 0; k < nf; ++k) {
    const flapfe_step_stats *r = &jobs[k].range;
    const flapfe_cycle_peaks *c = &jobs[k].pk;
    fprintf(fr, "%g,%.6g,%.6g,%.6g,%d,%.3f,%.6g,%.6g,%.6g,%d,%d\n", jobs[k].f, r->max_slope,
            r->max_deflection_ratio, r->max_panel_ratio, r->linear_range_exceeded,
            jobs[k].seconds, c->max_slope, c->max_deflection_ratio, c->max_panel_ratio,
            c->linear_range_exceeded, c->model_range_exceeded);
    printf("%7.2f | %9.3f %10.3f %10.2f | %6s | %9s | %8.1f\n", jobs[k].f, c->max_slope,
           c->max_deflection_ratio, c->max_panel_ratio,
           c->linear_range_exceeded ? "beyond" : "within",
           c->model_range_exceeded ? "beyond" : "within", jobs[k].seconds);
  }
  fclose(fr);
  /* 11.6 Hz: the cycle, its harmonics and the modes' shares */
  const job *d = NULL;
  for (size_t k = 0; k < nf; ++k)
    if (fabs(jobs[k].f - DETAIL_HZ) < 1e-9) d = &jobs[k];
  if (d) {
    FILE *fc = open_out(out, "cycle_11.6Hz.csv"), *fh = open_out(out, "harmonics_11.6Hz.csv");
    FILE *fq = open_out(out, "modal_contributions_11.6Hz.csv");
    if (!fc || !fh || !fq) return 1;
    fputs("t,Fz,My,Fz_inertial,My_inertial,Fz_elastic,My_elastic,Fz_aero,My_aero,Fz_rigid,My_rigid,"
          "flap_moment\n", fc);
    for (size_t s = 0; s < SPC; ++s) {
      for (int c = 0; c < R_N; ++c) fprintf(fc, "%s%.6g", c ? "," : "", d->rec[s][c]);
      fputc('\n', fc);
    }
    fclose(fc);
    fputs("harmonic,freq_hz,My_amplitude\n", fh);
    printf("\nAt %.1f Hz: harmonics of the root bending moment My (amplitude, mN m):", DETAIL_HZ);
    for (int k = 0; k <= 6; ++k) {
      double re = 0, im = 0;
      for (size_t s = 0; s < SPC; ++s) {
        const double a = 2 * PI * k * (double)s / SPC;
        re += d->rec[s][R_MY] * cos(a), im -= d->rec[s][R_MY] * sin(a);
      }
      const double amp = (k ? 2.0 : 1.0) * sqrt(re * re + im * im) / SPC;
      fprintf(fh, "%d,%.6g,%.6g\n", k, k * DETAIL_HZ, amp);
      printf(" %d: %.3f", k, 1e3 * amp);
    }
    fclose(fh);
    printf("\nshare of each mode in the elastic root moment (peak of lambda_i L_i eta_i):\n");
    fputs("mode,freq_hz,kind,peak_My\n", fq);
    double peak_sum = 0, peak_tot = 0;
    for (size_t s = 0; s < SPC; ++s) {
      double sum = 0;
      for (size_t i = 0; i < nmodes; ++i) sum += d->modal[s][i];
      peak_sum = fmax(peak_sum, fabs(sum)), peak_tot = fmax(peak_tot, fabs(d->rec[s][R_MY]));
    }
    for (size_t i = 0; i < nmodes; ++i) {
      double pk = 0;
      for (size_t s = 0; s < SPC; ++s) pk = fmax(pk, fabs(d->modal[s][i]));
      fprintf(fq, "%zu,%.6g,%s,%.6g\n", i + 1, hz[i], kind[i], pk);
      printf("  mode %zu (%.1f Hz, %s): %.3f mN m\n", i + 1, hz[i], kind[i], 1e3 * pk);
    }
    printf("  the first %zu modes together: peak %.3f mN m of the total %.3f mN m\n", nmodes,
           1e3 * peak_sum, 1e3 * peak_tot);
    fclose(fq);
  }
  /* the plots (gnuplot, if present): the peaks against frequency, each part of
   * the flexible wing beside the rigid wing's total, with the frequencies
   * where a harmonic of the stroke meets one of the first two modes (k f =
   * f_mode); and the cycle at DETAIL_HZ over its fraction, Fz and My with
   * their parts, the flap angle, the stroke reversals marked */
  char marks[2048] = "";
  size_t ml = 0;
  double fmin = freqs[0], fmax_ = freqs[0];
  for (size_t k = 1; k < nf; ++k) fmin = fmin < freqs[k] ? fmin : freqs[k], fmax_ = fmax_ > freqs[k] ? fmax_ : freqs[k];
  for (int m = 0; m < 2; ++m)
    for (int k = 1; k <= 6; ++k) {
      const double fk = (m ? sh.f2 : sh.f1) / k;
      if (fk < fmin || fk > fmax_ || ml + 200 >= sizeof marks) continue;
      ml += (size_t)snprintf(marks + ml, sizeof marks - ml,
                             "set arrow from %.4g, graph 0 to %.4g, graph 1 nohead dt 3 lc 'gray'\n"
                             "set label '%d f%d' at %.4g, graph %.2f right rotate by 90 tc 'gray' font ',8'\n",
                             fk, fk, k, m + 1, fk, m ? 0.72 : 0.97); /* mode 2's lower: no overprint */
    }
  char script[12288];
  const char *mtitle = mass_damping ? (geometry == FLAPFE_GEOMETRY_LINEAR
                                            ? "linear plate, mass-proportional damping 2 % at mode 1"
                                            : "von Karman plate, mass-proportional damping 2 % at mode 1")
                       : geometry == FLAPFE_GEOMETRY_LINEAR
                           ? "linear plate, Rayleigh 2 % at modes 1-2"
                           : "von Karman plate, consistent Rayleigh 2 % at modes 1-2";
  int len = snprintf(script, sizeof script,
           "set terminal pngcairo size 1100,520 noenhanced\nset datafile separator ','\n"
           "set output '%s/root_loads_vs_frequency.png'\nset multiplot layout 1,2 title "
           "\"Insect wing, %s: peaks of the periodic cycle's root loads\\n(dashed: a "
           "stroke harmonic k f meets mode 1 or 2)\"\n%s"
           "set xlabel 'flapping frequency [Hz]'\nset key below font ',9'\n"
           "set ylabel 'peak root shear force Fz [N]'\n"
           "plot '%s/sweep.csv' u 1:4 w lp lw 2 t 'flexible wing, total', "
           "'' u 1:6 w lp t 'rigid-body inertia', '' u 1:8 w lp t 'deformation', "
           "'' u 1:10 w lp t 'air', '' u 1:12 w lp dt 2 t 'rigid wing, total'\n"
           "set ylabel 'peak root bending moment My [N m]'\n"
           "plot '%s/sweep.csv' u 1:5 w lp lw 2 t 'flexible wing, total', "
           "'' u 1:7 w lp t 'rigid-body inertia', '' u 1:9 w lp t 'deformation', "
           "'' u 1:11 w lp t 'air', '' u 1:13 w lp dt 2 t 'rigid wing, total'\nunset multiplot\n",
           out, mtitle, marks, out, out);
  if (detail && len > 0 && (size_t)len < sizeof script)
    len += snprintf(script + len, sizeof script - (size_t)len,
           "unset arrow\nunset label\nset output '%s/cycle_11.6Hz.png'\n"
           "set multiplot layout 1,2 title \"Insect wing at 11.6 Hz, %s:\\nthe periodic cycle "
           "(dashed: stroke reversals)\"\n"
           "set xlabel 'fraction of the cycle'\nset xrange [0:1]\nset y2label 'flap angle [deg]'\n"
           "set y2tics\nset ytics nomirror\nset key below font ',9'\n"
           "set arrow from 0.25, graph 0 to 0.25, graph 1 nohead dt 2\n"
           "set arrow from 0.75, graph 0 to 0.75, graph 1 nohead dt 2\n"
           "ph(t) = t * 11.6 - floor(t * 11.6 + 1e-9)\n"
           "set ylabel 'root shear force Fz [N]'\n"
           "plot '%s/cycle_11.6Hz.csv' u (ph($1)):2 w l lw 2 t 'total (reactions)', "
           "'' u (ph($1)):4 w l t 'rigid-body inertia', '' u (ph($1)):6 w l t 'deformation', "
           "'' u (ph($1)):8 w l t 'air', '' u (ph($1)):10 w l dt 2 t 'rigid wing, total', "
           "'' u (ph($1)):(30 * sin(2 * pi * 11.6 * $1)) axes x1y2 w l lc 'gray' t 'flap angle'\n"
           "set ylabel 'root bending moment My [N m]'\n"
           "plot '%s/cycle_11.6Hz.csv' u (ph($1)):3 w l lw 2 t 'total (reactions)', "
           "'' u (ph($1)):5 w l t 'rigid-body inertia', '' u (ph($1)):7 w l t 'deformation', "
           "'' u (ph($1)):9 w l t 'air', '' u (ph($1)):11 w l dt 2 t 'rigid wing, total', "
           "'' u (ph($1)):(30 * sin(2 * pi * 11.6 * $1)) axes x1y2 w l lc 'gray' t 'flap angle'\n"
           "unset multiplot\n", out, mtitle, out, out);
  if (len > 0 && (size_t)len < sizeof script && ex_gnuplot(script) == 0)
    printf("\nplots: %s/root_loads_vs_frequency.png%s\n", out, detail ? ", cycle_11.6Hz.png" : "");
  printf("results in %s: sweep.csv, range.csv, modes.csv, modes.vtk (the section as cell data)%s\n",
         out, detail ? ", cycle_11.6Hz.csv, harmonics_11.6Hz.csv, modal_contributions_11.6Hz.csv, "
                       "cycle.pvd with cycle_vtk/" : "");
  free(jobs), free(Mphi), free(phi), free(rig);
  flapfe_aero_free(ae);
  flapfe_modal_free(md), flapfe_model_free(mo), flapfe_mesh_free(mesh);
  return 0;
}
