/*
 * custom_motion - a host-supplied motion law driving the integrator: the
 * pattern a host program follows to get root loads for its own kinematics.
 *
 * The wing is a small aluminium plate (100 mm x 40 mm x 1.5 mm, clamped at
 * its root chord) flapping with a smoothed-triangle stroke and a pitch
 * reversal, both defined by the host in a callback with its own data and
 * destructor. It prints, over the third cycle, the peak root shear force and
 * bending moment and how much of them is rigid-body inertia and how much
 * comes from the wing's deformation, and records the cycle's time history
 * (tip displacement, root loads) with the library's CSV recorder to
 * results/custom_motion/history.csv.
 *
 * Usage: custom_motion [frequency_hz]   (default 10; at 15 Hz and more the
 * plate bends beyond the linear range, and the output says so)
 */
#define _POSIX_C_SOURCE 200809L
#include "example_util.h"

/* The host's motion parameters, owned by the kinematics once created. */
typedef struct stroke {
  double f, amp, pitch, sharp; /* Hz, rad, rad, stroke shape (1 = sine) */
} stroke;

/* theta = amp * tanh(k sin wt)/tanh(k): a flattened (triangle-like) stroke;
 * beta = pitch * cos(wt) turns the wing over at stroke reversal. */
static int stroke_law(double t, flapfe_flap_pitch *o, void *user) {
  const stroke *s = user;
  const double w = 2 * 3.14159265358979323846 * s->f, k = s->sharp, n = tanh(k);
  const double sn = sin(w * t), cs = cos(w * t), th = tanh(k * sn), sech2 = 1 - th * th;
  o->theta = s->amp * th / n;
  o->theta_dot = s->amp / n * sech2 * k * w * cs;
  o->theta_ddot = s->amp / n * k * w * w * (-2 * th * sech2 * k * cs * cs - sech2 * sn);
  o->beta = s->pitch * cs;
  o->beta_dot = -s->pitch * w * sn;
  o->beta_ddot = -s->pitch * w * w * cs;
  return 0;
}

int main(int argc, char **argv) {
  double f = 10.0;
  if (ex_wants_help(argc, argv)) {
    fputs("usage: custom_motion [FREQUENCY]\n"
          "A host's own motion law (a flattened stroke with pitch reversal) on a 100 mm\n"
          "aluminium plate: root loads of the third cycle and their time history.\n"
          "  FREQUENCY      flapping frequency [Hz] (10)\n", stdout);
    return 0;
  }
  if (argc > 2 || (argc == 2 && (!ex_number(argv[1], &f) || f <= 0)))
    return ex_bad("custom_motion", argc, argv, 1);
  plate_args a = plate_args_default(20, 8, 5, "");
  a.L = 0.1, a.B = 0.04, a.H = 1.5e-3, a.E = 60e9, a.nu = 0.33, a.rho = 2400;
  flapfe_model *mo = plate_model(&a);
  if (!mo) return 1;
  stroke *s = malloc(sizeof *s);
  if (!s) return 1;
  *s = (stroke){f, 1.0, 0.6, 2.0};
  flapfe_kinematics *k = NULL;
  flapfe_integrator *it = NULL;
  /* the kinematics owns s from here on and frees it with free() */
  int st = flapfe_kinematics_create_flap_pitch(stroke_law, s, free, &k);
  double ew = 0, ed = 0;
  if (!st) st = flapfe_kinematics_check(k, 0.37 / f, 1e-6 / f, &ew, &ed);
  if (!st) st = flapfe_model_setup_rotation(mo, FLAPFE_STIFFENING_MEMBRANE);
  if (!st) st = flapfe_integrator_create(mo, k, NULL, NULL, &it);
  flapfe_history *hist = NULL;
  const double tip[2] = {0.1, 0.02};
  if (!st && ex_mkdirs("results/custom_motion") == 0)
    st = flapfe_history_create(it, 1, tip, NULL, "results/custom_motion/history.csv", &hist);
  const int per = 200;
  const double dt = 1.0 / (f * per);
  double peak[3][2] = {{0}}; /* total, inertial, elastic x (Fz, My) */
  for (int step = 1; step <= 3 * per && !st; ++step) {
    if ((st = flapfe_integrator_step(it, dt))) break;
    if (step <= 2 * per) continue;
    flapfe_root_loads L = FLAPFE_ROOT_LOADS_INIT;
    flapfe_integrator_root_loads(it, NULL, &L);
    if (hist && (st = flapfe_history_record(hist))) break;
    const double *v[3] = {L.total, L.inertial, L.elastic};
    for (int c = 0; c < 3; ++c) {
      peak[c][0] = fmax(peak[c][0], fabs(v[c][2]));
      peak[c][1] = fmax(peak[c][1], fabs(v[c][4]));
    }
  }
  if (st) {
    fprintf(stderr, "custom_motion: %s: %s\n", flapfe_strerror(st), flapfe_last_error());
  } else {
    printf("host motion law at %g Hz (derivative check: omega %.1e, omega_dot %.1e)\n", f, ew,
           ed);
    printf("third cycle, peaks   %12s %12s\n", "shear Fz [N]", "moment My [N m]");
    printf("  total (reactions)  %12.5f %12.6f\n", peak[0][0], peak[0][1]);
    printf("  rigid-body inertia %12.5f %12.6f\n", peak[1][0], peak[1][1]);
    printf("  from deformation   %12.5f %12.6f\n", peak[2][0], peak[2][1]);
    /* how far the wing bent: the linear plate holds to about 1 % up to
     * slopes of 0.1 rad (flapfe/model.h, flapfe_deflection_measures) */
    flapfe_step_stats ss = FLAPFE_STEP_STATS_INIT;
    if ((st = flapfe_integrator_step_stats(it, &ss)))
      fprintf(stderr, "custom_motion: %s: %s\n", flapfe_strerror(st), flapfe_last_error());
    else
      printf("largest deflection %.3g of the span, slope %.3g rad: %s\n",
             ss.max_deflection_ratio, ss.max_slope,
             ss.linear_range_exceeded ? "beyond the linear plate's range (try the von Karman "
                                        "geometry)" : "within the linear plate's range");
  }
  if (!st && hist) printf("time history: results/custom_motion/history.csv\n");
  flapfe_history_free(hist);
  flapfe_integrator_free(it);
  flapfe_kinematics_free(k); /* calls free(s) */
  flapfe_model_free(mo);
  return st ? 1 : 0;
}
