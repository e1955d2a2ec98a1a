/*
 * flap_aero - a rectangular plate flapping with harmonic flap and pitch,
 * loaded by its inertia and by the air (blade-element or the paper's
 * quasi-steady model), coupled into every step; the aerodynamic root loads,
 * the lift along the flap axis (towards inertial -Y, the stroke plane's normal) against
 * the wing's weight, and the aerodynamic power.
 *
 * theta = A sin(2 pi f t), beta = mean + B sin(2 pi f t + phase) (degrees on
 * the command line). Options, defaults in brackets:
 *   --span [0.1] --chord [0.04] --thickness [1e-3] --E [70e9] --nu [0.3]
 *   --rho [2700] --nx [20] --ny [8] --freq [10] --flap-amp [40] --pitch-amp [45]
 *   --pitch-phase [90] --pitch-mean [0] --model blade-element|quasi-steady|none
 *   --fit dickinson|wang --terms all|translational,rotational,added-mass
 *   --pitch-axis [0] --air-density [1.225] --free-stream [0] (m/s, air along +Y)
 *   --cycles [3] --dt [1e-4] --rigid (loads on the undeformed wing following the
 *   motion, no structural solve) --csv (one row per step:
 *   t,theta,beta,Fx,Fy,Fz,Mx,My,Mz,lift,power; aerodynamic root loads in body
 *   axes about the root origin) --out [results/flap_aero]
 * Without --csv: a summary of the last cycle and a PNG (aero vs inertial root
 * moment) in --out. Exits non-zero on any failure.
 */
#define _POSIX_C_SOURCE 200809L
#include "example_util.h"

static const double DEG = 3.14159265358979323846 / 180.0;

static void usage(FILE *to) {
  fputs("usage: flap_aero [options]\n"
        "A plate flapping and pitching in air: root loads, lift and power over the cycles.\n"
        "  --span L, --chord C  plate size [m] (0.1, 0.04; also --length, --width)\n"
        "  --thickness H        [m] (0.001); --E [Pa] (70e9), --nu (0.3), --rho [kg/m^3] (2700)\n"
        "  --nx N, --ny N       elements (20, 8)\n"
        "  --freq F             flapping frequency [Hz] (10)\n"
        "  --flap-amp DEG       flap amplitude [deg] (40)\n"
        "  --pitch-amp DEG      pitch amplitude [deg] (45)\n"
        "  --pitch-phase DEG    pitch lead over the flap [deg] (90)\n"
        "  --pitch-mean DEG     mean pitch [deg] (0)\n"
        "  --model M            blade-element, quasi-steady (the paper's, needs\n"
        "                       --free-stream) or none (blade-element)\n"
        "  --fit dickinson|wang blade-element force coefficients (dickinson)\n"
        "  --terms T,...        all, or translational, rotational, added-mass (all)\n"
        "  --pitch-axis Y       chordwise position of the pitch axis [m] (0)\n"
        "  --air-density R      [kg/m^3] (1.225)\n"
        "  --free-stream U      air speed along the inertial +Y [m/s] (0)\n"
        "  --cycles N           cycles to run (3)\n"
        "  --dt DT              time step [s] (1e-4)\n"
        "  --rigid              a rigid wing (no deformation)\n"
        "  --csv                t,theta,beta,Fx,Fy,Fz,Mx,My,Mz,lift,power on standard output\n"
        "  --out DIR            output folder (results/flap_aero)\n", to);
}

static int parse_terms(const char *s, unsigned *t) {
  *t = 0;
  char buf[128];
  if (strlen(s) >= sizeof buf) return 0;
  strcpy(buf, s);
  for (char *tok = strtok(buf, ","); tok; tok = strtok(NULL, ",")) {
    if (!strcmp(tok, "all")) *t |= FLAPFE_AERO_ALL;
    else if (!strcmp(tok, "translational")) *t |= FLAPFE_AERO_TRANSLATIONAL;
    else if (!strcmp(tok, "rotational")) *t |= FLAPFE_AERO_ROTATIONAL;
    else if (!strcmp(tok, "added-mass")) *t |= FLAPFE_AERO_ADDED_MASS;
    else return 0;
  }
  return *t != 0 && s[strlen(s) - 1] != ',' && !strstr(s, ",,");
}

int main(int argc, char **argv) {
  plate_args a = plate_args_default(20, 8, 1, "results/flap_aero");
  a.L = 0.1, a.B = 0.04, a.H = 1e-3, a.E = 70e9, a.nu = 0.3, a.rho = 2700;
  double f = 10, amp = 40, pamp = 45, phase = 90, pmean = 0, ya = 0, rho_air = 1.225, U = 0;
  double cycles = 3, dt = 1e-4;
  int model = 1, rigid = 0; /* 0 none, 1 blade element, 2 quasi-steady */
  flapfe_blade_element_options be = FLAPFE_BLADE_ELEMENT_OPTIONS_INIT;
  if (ex_wants_help(argc, argv)) {
    usage(stdout);
    return 0;
  }
  for (int i = 1; i < argc; ++i) {
    const char *o = argv[i];
    if (!strcmp(o, "--span") || !strcmp(o, "--chord")) { /* aliases of the plate size */
      double v;
      if (i + 1 >= argc || !ex_number(argv[i + 1], &v) || v <= 0)
        return ex_bad("flap_aero", argc, argv, i);
      ++i;
      if (o[2] == 's') a.L = v;
      else a.B = v;
      continue;
    }
    const int p = plate_arg(argc, argv, &i, &a);
    if (p < 0) return ex_bad("flap_aero", argc, argv, i);
    if (p) continue;
    if (!strcmp(o, "--rigid")) { rigid = 1; continue; }
    if (i + 1 >= argc) return ex_bad("flap_aero", argc, argv, i);
    const char *v = argv[++i];
    if (!strcmp(o, "--model")) {
      if (!strcmp(v, "none")) model = 0;
      else if (!strcmp(v, "blade-element")) model = 1;
      else if (!strcmp(v, "quasi-steady")) model = 2;
      else return ex_bad("flap_aero", argc, argv, i - 1);
      continue;
    }
    if (!strcmp(o, "--fit")) {
      if (!strcmp(v, "dickinson")) be.fit = FLAPFE_FIT_DICKINSON;
      else if (!strcmp(v, "wang")) be.fit = FLAPFE_FIT_WANG;
      else return ex_bad("flap_aero", argc, argv, i - 1);
      continue;
    }
    if (!strcmp(o, "--terms")) {
      if (!parse_terms(v, &be.terms)) return ex_bad("flap_aero", argc, argv, i - 1);
      continue;
    }
    static const char *const names[] = {"--freq", "--flap-amp", "--pitch-amp", "--pitch-phase",
                                        "--pitch-mean", "--pitch-axis", "--air-density",
                                        "--free-stream", "--cycles", "--dt"};
    double *dst[] = {&f, &amp, &pamp, &phase, &pmean, &ya, &rho_air, &U, &cycles, &dt};
    int k = -1;
    for (int j = 0; j < 10; ++j)
      if (!strcmp(o, names[j])) k = j;
    double d;
    if (k < 0 || !ex_number(v, &d)) return ex_bad("flap_aero", argc, argv, i - 1);
    if ((k == 0 || k == 6 || k == 8 || k == 9) && !(d > 0)) return ex_bad("flap_aero", argc, argv, i - 1);
    *dst[k] = d;
  }
  const double steps_d = cycles / (f * dt);
  if (steps_d > 1e7 || steps_d < 1) {
    fprintf(stderr, "flap_aero: %g cycles at dt = %g is %g steps (1 .. 1e7 allowed)\n", cycles,
            dt, steps_d);
    return 2;
  }
  const long steps = (long)ceil(steps_d - 1e-9), per = (long)ceil(1.0 / (f * dt) - 1e-9);
  flapfe_model *mo = plate_model(&a);
  if (!mo) return 1;
  const flapfe_harmonic h = {sizeof(flapfe_harmonic), f, amp * DEG, 0.0, 0.0, pamp * DEG, phase * DEG, pmean * DEG};
  flapfe_kinematics *kin = NULL;
  flapfe_aero *ae = NULL;
  flapfe_integrator *it = NULL;
  const double uinf[3] = {0.0, U, 0.0};
  be.rho_air = rho_air, be.pitch_axis = ya;
  memcpy(be.free_stream, uinf, sizeof uinf);
  int st = flapfe_kinematics_create_harmonic(&h, &kin);
  if (!st) st = flapfe_model_setup_rotation(mo, FLAPFE_STIFFENING_MEMBRANE);
  if (!st && model == 1) st = flapfe_aero_create_blade_element(mo, &be, &ae);
  if (!st && model == 2) st = flapfe_aero_create_quasi_steady(mo, rho_air, uinf, &ae);
  if (!st && !rigid) st = flapfe_integrator_create(mo, kin, ae, NULL, &it);
  FILE *cyc = NULL;
  if (!st && !a.csv) {
    char path[1100];
    snprintf(path, sizeof path, "%s/last_cycle.csv", a.out);
    if (ex_mkdirs(a.out) || !(cyc = fopen(path, "w"))) {
      fprintf(stderr, "flap_aero: cannot write %s\n", path);
      st = FLAPFE_EIO;
    } else {
      fputs("t,aero_My,inertial_My,total_My,lift\n", cyc);
    }
  }
  if (!st && a.csv) puts("t,theta,beta,Fx,Fy,Fz,Mx,My,Mz,lift,power");
  double peak[3] = {0, 0, 0}, mean_lift = 0.0, mean_power = 0.0;
  const size_t n = flapfe_model_dof_count(mo);
  double *fbuf = calloc(n, sizeof *fbuf);
  flapfe_mass_properties mp;
  if (!fbuf) st = FLAPFE_ENOMEM;
  if (!st) st = flapfe_model_mass_properties(mo, NULL, &mp);
  for (long s = 1; s <= steps && !st; ++s) {
    const double t = s * dt;
    flapfe_rigid_state rs;
    flapfe_aero_loads al = FLAPFE_AERO_LOADS_INIT;
    double aero[6] = {0}, inertial[6] = {0}, total[6] = {0};
    if (!rigid) {
      if ((st = flapfe_integrator_step(it, dt))) break;
      flapfe_root_loads rl = FLAPFE_ROOT_LOADS_INIT;
      if ((st = flapfe_integrator_root_loads(it, NULL, &rl))) break;
      memcpy(aero, rl.aero, sizeof aero), memcpy(inertial, rl.inertial, sizeof inertial);
      memcpy(total, rl.total, sizeof total);
    }
    if ((st = flapfe_kinematics_eval(kin, t, &rs))) break;
    if (ae) {
      /* the flexible wing's air at its state, or the rigid wing's: the root
       * loads of the plate load either way (as the integrator reports them) */
      st = rigid ? flapfe_aero_evaluate(ae, t, &rs, NULL, NULL, NULL, fbuf, n, NULL, &al)
                 : flapfe_integrator_aero_loads(it, NULL, 0, NULL, &al);
      if (!st && rigid) st = flapfe_model_resultants(mo, fbuf, NULL, aero);
      if (st) break;
    }
    if (rigid) { /* the rigid wing's inertia: -m (w' x c + w x (w x c)), -(J w' + w x J w) */
      const double *w = rs.omega, *wd = rs.omega_dot, *J = mp.inertia, *c = mp.com;
      double Jw[3], Jwd[3];
      for (int i = 0; i < 3; ++i) {
        Jw[i] = Jwd[i] = 0;
        for (int k = 0; k < 3; ++k) Jw[i] += J[i + 3 * k] * w[k], Jwd[i] += J[i + 3 * k] * wd[k];
      }
      const double wc[3] = {w[1] * c[2] - w[2] * c[1], w[2] * c[0] - w[0] * c[2], w[0] * c[1] - w[1] * c[0]};
      for (int i = 0; i < 3; ++i) {
        const int j = (i + 1) % 3, k = (i + 2) % 3;
        inertial[i] = -mp.mass * ((wd[j] * c[k] - wd[k] * c[j]) + (w[j] * wc[k] - w[k] * wc[j]));
        inertial[3 + i] = -(Jwd[i] + w[j] * Jw[k] - w[k] * Jw[j]);
      }
    }
    flapfe_flap_pitch fp;
    if ((st = flapfe_kinematics_angles(kin, t, &fp))) break;
    if (a.csv)
      printf("%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g\n", t, fp.theta, fp.beta,
             aero[0], aero[1], aero[2], aero[3], aero[4], aero[5], al.lift, al.power);
    if (s > steps - per) {
      peak[0] = fmax(peak[0], fabs(aero[4])), peak[1] = fmax(peak[1], fabs(inertial[4]));
      peak[2] = fmax(peak[2], fabs(aero[2]));
      mean_lift += al.lift / per, mean_power += al.power / per;
      if (cyc) fprintf(cyc, "%.6g,%.6g,%.6g,%.6g,%.6g\n", t, aero[4], inertial[4], total[4],
                       al.lift);
    }
  }
  free(fbuf);
  if (cyc && fclose(cyc) != 0 && !st) st = FLAPFE_EIO;
  if (st) {
    fprintf(stderr, "flap_aero: %s: %s\n", flapfe_strerror(st), flapfe_last_error());
  } else if (!a.csv) {
    printf("plate %g x %g m, %g Hz, flap %g deg, pitch %g deg (phase %g), %s%s\n", a.L, a.B, f,
           amp, pamp, phase, model == 1 ? "blade element" : model == 2 ? "quasi-steady" : "no air",
           rigid ? ", rigid wing" : "");
    printf("last cycle: peak aerodynamic root moment My %.4g N m, inertial %.4g N m\n", peak[0],
           peak[1]);
    printf("            peak aerodynamic root force Fz %.4g N, mean power %.4g W\n", peak[2],
           mean_power);
    /* lift along the flap axis (towards inertial -Y, the stroke plane's normal) */
    printf("            mean lift %.4g N = %.3g times the wing's weight (%.4g N)\n", mean_lift,
           mean_lift / (9.81 * mp.mass), 9.81 * mp.mass);
    char script[2600];
    snprintf(script, sizeof script,
             "set terminal pngcairo size 900,500 noenhanced\nset output '%s/last_cycle.png'\n"
             "set datafile separator ','\nset key autotitle columnhead\nset xlabel 't [s]'\n"
             "set title 'A flapping plate in air: its root moment over the last cycle, by part'\n"
             "set ylabel 'root moment My [N m]'\nplot '%s/last_cycle.csv' u 1:2 w l, '' u 1:3 w l, "
             "'' u 1:4 w l\n", a.out, a.out);
    if (ex_gnuplot(script) == 0) printf("plot: %s/last_cycle.png\n", a.out);
  }
  flapfe_integrator_free(it);
  flapfe_aero_free(ae);
  flapfe_kinematics_free(kin);
  flapfe_model_free(mo);
  return st ? 1 : 0;
}
