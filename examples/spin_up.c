/*
 * spin_up - tip deflection and root loads of a cantilever plate spun up about
 * the chordwise axis y through its root (paper Fig. 6; Kane, Ryan & Banerjee
 * 1987), with the corrected spin-up law
 *   omega(t) = omega_s (t/t_s - sin(2 pi t/t_s)/(2 pi)), t <= t_s.
 *
 * With no arguments: (1) the Table 1 plate, omega_s = 10 rad/s, t_s = 15 s,
 * with and without dynamic stiffening (Fig. 6); (2) Kane's beam as its plate
 * stand-in (reference section 4) for omega_s = 4, 6, 10 rad/s, with and
 * without stiffening. Writes CSV files, the deformed plate of the Fig. 6 run
 * every second for ParaView (fig6_vtk/wing.pvd) and, with gnuplot, a PNG plot
 * to results/spin_up/ (--out DIR).
 *
 * Options: the plate options of plate_modes and --omega-s W --t-s T
 * --t-end T2 --dt DT --stiffening none|strip|membrane --geometry
 * linear|von-karman (von Karman: the stiffening comes from the plate's own
 * in-plane field, use it with --stiffening none) --csv. With --csv,
 * standard output is exactly "t,tip_w,root_Fz,root_My" and one row per step:
 * tip_w is w at (x = L, mid-chord), root_Fz and root_My the shear force and
 * the bending moment about the root line (body axes, about the origin) that
 * the wing exerts on its root. Bad options: usage on standard error, status 2.
 * A run that diverges (the linear plate without stiffening softens past its
 * first frequency; the library stops it when the deflection passes the
 * span) keeps the rows before it, says so on standard error and exits with
 * status 3; in the reproduction that is the expected "without" result.
 */
#define _POSIX_C_SOURCE 200809L
#include "example_util.h"

static void usage(FILE *f, const plate_args *d) {
  fputs("usage: spin_up [plate options] [--omega-s W] [--t-s T] [--t-end T2] [--dt DT]\n"
        "               [--stiffening none|strip|membrane] [--geometry linear|von-karman]\n"
        "A cantilever plate spun up about the chordwise axis through its root; with no\n"
        "options the paper's Fig. 6 and Kane's spin-up.\n"
        "  --omega-s W        final spin rate [rad/s] (10)\n"
        "  --t-s T            spin-up time [s] (15)\n"
        "  --t-end T2         end of the run [s] (30)\n"
        "  --dt DT            time step [s] (0.01)\n"
        "  --stiffening S     none, strip or membrane (strip)\n"
        "  --geometry G       linear or von-karman (with --stiffening none) (linear)\n"
        "  exit status 3: the run diverged (the rows before it are kept)\n", f);
  ex_plate_help(f, d);
}

typedef struct run {
  double ws, ts, tend, dt;
  int stiff;
} run;

/* Runs one spin-up, writing CSV rows to out (may be NULL) and, if vtk_dir is
 * given, the deformed wing every second as VTK files collected in a .pvd. */
static int spin(const plate_args *a, const run *r, FILE *out, const char *vtk_dir,
                double *peak, double *late, double *t_div) {
  *peak = *late = 0.0;
  *t_div = 0.0;
  flapfe_model *mo = plate_model(a);
  if (!mo) return 1;
  flapfe_kinematics *k = NULL;
  flapfe_integrator *it = NULL;
  const double axis[3] = {0, 1, 0};
  int st = flapfe_model_setup_rotation(mo, (flapfe_stiffening)r->stiff);
  if (!st) st = flapfe_kinematics_create_spin_up(axis, r->ws, r->ts, &k);
  if (!st) st = flapfe_integrator_create(mo, k, NULL, NULL, &it);
  const size_t n = flapfe_model_dof_count(mo);
  double *q = malloc(n * sizeof *q);
  if (!q) st = FLAPFE_ENOMEM;
  *peak = *late = 0.0;
  const long steps = (long)floor(r->tend / r->dt + 0.5);
  const long every = (long)floor(1.0 / r->dt + 0.5);
  enum { MAXF = 512 };
  static char names[MAXF][1100];
  const char *files[MAXF];
  double times[MAXF];
  size_t nf = 0;
  for (long s = 1; s <= steps && !st; ++s) {
    if ((st = flapfe_integrator_step(it, r->dt))) break;
    double d[3];
    flapfe_root_loads L = FLAPFE_ROOT_LOADS_INIT;
    flapfe_integrator_state(it, q, NULL, NULL, n);
    if ((st = flapfe_model_probe(mo, q, a->L, 0.5 * a->B, d))) break;
    flapfe_integrator_root_loads(it, NULL, &L);
    const double t = flapfe_integrator_time(it);
    if (out) fprintf(out, "%.6g,%.10g,%.10g,%.10g\n", t, d[2], L.total[2], L.total[4]);
    *peak = fmax(*peak, fabs(d[2]));
    if (t > r->ts + 1.0) *late = fmax(*late, fabs(d[2]));
    if (vtk_dir && every > 0 && s % every == 0 && nf < MAXF) {
      snprintf(names[nf], sizeof names[nf], "%s/wing_%04zu.vtk", vtk_dir, nf);
      if ((st = flapfe_integrator_write_vtk(it, names[nf]))) break;
      /* the .pvd sits in vtk_dir: refer to the files by their base names */
      files[nf] = strrchr(names[nf], '/') + 1;
      times[nf++] = t;
    }
  }
  if (!st && vtk_dir && nf) {
    char pvd[1100];
    snprintf(pvd, sizeof pvd, "%s/wing.pvd", vtk_dir);
    st = flapfe_write_pvd(nf, times, files, pvd);
  }
  if (st == FLAPFE_EDIVERGED) *t_div = flapfe_integrator_time(it) + r->dt;
  else if (st) fprintf(stderr, "spin_up: %s: %s\n", flapfe_strerror(st), flapfe_last_error());
  free(q);
  flapfe_integrator_free(it);
  flapfe_kinematics_free(k);
  flapfe_model_free(mo);
  return st;
}

static int reproduce(const char *dir) {
  if (ex_mkdirs(dir)) {
    fprintf(stderr, "spin_up: cannot create %s\n", dir);
    return 1;
  }
  char path[1200], script[8192];
  int st = 0;
  /* (1) Fig. 6: Table 1 plate */
  plate_args t1 = plate_args_default(16, 8, 5, dir);
  printf("Paper Fig. 6: Table 1 plate spun up to 10 rad/s in 15 s about y\n");
  for (int m = 0; m < 2 && !st; ++m) {
    run r = {10.0, 15.0, 30.0, 0.01, m == 0 ? FLAPFE_STIFFENING_STRIP : FLAPFE_STIFFENING_NONE};
    snprintf(path, sizeof path, "%s/fig6_%s.csv", dir, m == 0 ? "strip" : "none");
    FILE *f = fopen(path, "w");
    if (!f) return 1;
    fputs("t,tip_w,root_Fz,root_My\n", f);
    double peak = 0.0, late = 0.0;
    char vtk[1100];
    snprintf(vtk, sizeof vtk, "%s/fig6_vtk", dir);
    double t_div = 0.0;
    st = (m == 0 && ex_mkdirs(vtk)) ? 1
                                     : spin(&t1, &r, f, m == 0 ? vtk : NULL, &peak, &late, &t_div);
    fclose(f);
    if (st == FLAPFE_EDIVERGED && m == 1) {
      printf("  %-14s diverges: the deflection passes the span at t = %.2f s  -> %s\n",
             "no stiffening", t_div, path);
      st = 0;
    } else {
      printf("  %-14s peak |tip w| %8.4f m, after t_s %8.4f m  -> %s\n",
             m == 0 ? "stiffening" : "no stiffening", peak, late, path);
    }
  }
  /* (2) Kane's spin-up, plate stand-in of the reference beam */
  plate_args kb = plate_args_default(20, 2, 5, dir);
  kb.L = 10.0, kb.B = 0.3, kb.H = 0.02, kb.nu = 0.0, kb.rho = 200.0;
  printf("\nKane, Ryan & Banerjee (1987) spin-up, T = 15 s (first frequency 3.80 rad/s)\n");
  const double ws[3] = {4, 6, 10};
  for (int w = 0; w < 3 && !st; ++w)
    for (int m = 0; m < 2 && !st; ++m) {
      run r = {ws[w], 15.0, 30.0, 0.01, m == 0 ? FLAPFE_STIFFENING_STRIP : FLAPFE_STIFFENING_NONE};
      snprintf(path, sizeof path, "%s/kane_%g_%s.csv", dir, ws[w], m == 0 ? "strip" : "none");
      FILE *f = fopen(path, "w");
      if (!f) return 1;
      fputs("t,tip_w,root_Fz,root_My\n", f);
      double peak = 0.0, late = 0.0;
      double t_div = 0.0;
      st = spin(&kb, &r, f, NULL, &peak, &late, &t_div);
      fclose(f);
      if (st == FLAPFE_EDIVERGED && m == 1) {
        printf("  omega_s %4.1f %-14s diverges: the deflection passes the span at t = %.2f s\n",
               ws[w], "no stiffening", t_div);
        st = 0;
      } else {
        printf("  omega_s %4.1f %-14s peak |tip w| %10.4g m, after t_s %10.4g m\n", ws[w],
               m == 0 ? "stiffening" : "no stiffening", peak, late);
      }
    }
  if (st) return st;
  snprintf(script, sizeof script,
           "set terminal png size 1100,450\nset output '%s/fig6_kane.png'\n"
           "set datafile separator ','\nset multiplot layout 1,2\nset grid\n"
           "set xlabel 't [s]'\nset ylabel 'tip deflection w [m]'\nset key left top\n"
           "set title 'Table 1 plate, spin-up to 10 rad/s (paper Fig. 6)'\n"
           "plot '%s/fig6_strip.csv' u 1:2 w l lw 2 t 'with stiffening', "
           "'%s/fig6_none.csv' u 1:2 w l t 'without'\n"
           "set title 'Kane spin-up, with stiffening'\nset yrange [-0.2:1.6]\n"
           "plot '%s/kane_4_strip.csv' u 1:2 w l lw 2 t '4 rad/s', "
           "'%s/kane_6_strip.csv' u 1:2 w l lw 2 t '6 rad/s', "
           "'%s/kane_10_strip.csv' u 1:2 w l lw 2 t '10 rad/s'\nunset multiplot\n",
           dir, dir, dir, dir, dir, dir);
  if (ex_gnuplot(script) == 0) printf("\nPlot written to %s/fig6_kane.png\n", dir);
  else fprintf(stderr, "spin_up: gnuplot not available, no plot\n");
  return 0;
}

int main(int argc, char **argv) {
  plate_args a = plate_args_default(16, 8, 5, "results/spin_up");
  run r = {10.0, 15.0, 30.0, 0.01, FLAPFE_STIFFENING_STRIP};
  int any = 0;
  if (ex_wants_help(argc, argv)) {
    usage(stdout, &a);
    return 0;
  }
  for (int i = 1; i < argc; ++i) {
    const int p = plate_arg(argc, argv, &i, &a);
    if (p == 1) {
      any |= strcmp(argv[i - 1], "--out") != 0; /* --out alone keeps the default run */
      continue;
    }
    if (p < 0 || i + 1 >= argc) return ex_bad("spin_up", argc, argv, i);
    const char *o = argv[i], *v = argv[++i];
    double d = 0;
    any = 1;
    if (!strcmp(o, "--geometry")) {
      if (!strcmp(v, "linear")) a.geometry = FLAPFE_GEOMETRY_LINEAR;
      else if (!strcmp(v, "von-karman")) a.geometry = FLAPFE_GEOMETRY_VON_KARMAN;
      else {
        return ex_bad("spin_up", argc, argv, i - 1);
      }
    } else if (!strcmp(o, "--stiffening")) {
      if (!strcmp(v, "none")) r.stiff = FLAPFE_STIFFENING_NONE;
      else if (!strcmp(v, "strip")) r.stiff = FLAPFE_STIFFENING_STRIP;
      else if (!strcmp(v, "membrane")) r.stiff = FLAPFE_STIFFENING_MEMBRANE;
      else return ex_bad("spin_up", argc, argv, i - 1);
    } else if (!ex_number(v, &d) || (strcmp(o, "--omega-s") && d <= 0)) {
      return ex_bad("spin_up", argc, argv, i - 1);
    } else if (!strcmp(o, "--omega-s")) r.ws = d;
    else if (!strcmp(o, "--t-s")) r.ts = d;
    else if (!strcmp(o, "--t-end")) r.tend = d;
    else if (!strcmp(o, "--dt")) r.dt = d;
    else return ex_bad("spin_up", argc, argv, i - 1);
  }
  if (!any) return reproduce(a.out);
  /* a run must be a run: at least one step of dt before t_end, and bounded */
  if (!(r.dt < r.tend) || r.tend / r.dt > 1e7) {
    fprintf(stderr, "spin_up: --t-end %g with --dt %g is %g steps (1 .. 1e7 allowed)\n", r.tend,
            r.dt, r.tend / r.dt);
    return 2;
  }
  if (a.csv) puts("t,tip_w,root_Fz,root_My");
  double peak, late, t_div;
  const int st = spin(&a, &r, a.csv ? stdout : NULL, NULL, &peak, &late, &t_div);
  if (st == FLAPFE_EDIVERGED) {
    fprintf(stderr, "spin_up: diverged at t = %g s (%s)\n", t_div, flapfe_last_error());
    return 3;
  }
  if (!a.csv && !st) printf("peak |tip w| %.6g m, after t_s + 1 s %.6g m\n", peak, late);
  return st ? 1 : 0;
}
