/*
 * The insect wing's main job against an independent non-linear dynamic model
 * (issue 31, item 3): CalculiX NLGEOM *DYNAMIC, one layer of C3D8I bricks
 * split r x r in-plane per wing cell, the root driven through the
 * main job's rotation (30 deg flap and pitch, ramped over two cycles), in
 * vacuum, undamped (ccx's alpha method, alpha = -0.05), 400 increments a
 * cycle: scripts/reference/insect_wing_dynamic_ccx.py F 3 400 30 r,
 * whose peaks over the cycles compared are the numbers below.
 *
 * The library: the same motion and the same 400 steps a cycle, undamped
 * Newmark, the von Karman plate (and the linear plate beside it, printed);
 * peaks of |w| at the leading- and trailing-edge tip nodes (body frame) and
 * of the root loads Fz, My over the first three cycles.
 *
 * The reference at small amplitude (0.3 deg, one cycle) against the linear
 * plate: refine 1 -> 2 moves its peaks from 7.6 / 22 / 9.2 / 5.6 % to 1.8 /
 * 5.5 / 2.7 / 1.0 % below the plate's (LE, TE, Fz, My): the brick model
 * converges to the plate as it is refined.
 */
#include "test_util.h"

#define PI 3.14159265358979323846

typedef struct peaks {
  double le, te, fz, my;
} peaks;

typedef struct windows {
  peaks first, all; /* over the first cycle; over all three */
} windows;

static void track(peaks *p, double le, double te, double fz, double my) {
  p->le = fmax(p->le, fabs(le)), p->te = fmax(p->te, fabs(te));
  p->fz = fmax(p->fz, fabs(fz)), p->my = fmax(p->my, fabs(my));
}

static windows run(double f, int geometry, double cycles) {
  flapfe_mesh *mesh = NULL;
  flapfe_model *mo = NULL;
  flapfe_wing_info info;
  flapfe_model_options mopt = FLAPFE_MODEL_OPTIONS_INIT;
  mopt.geometry = geometry;
  assert_ok(flapfe_wing_read(FLAPFE_DATA_DIR "/wings/insect_wing.txt", 1, NULL, 0, &mesh, &info));
  assert_ok(flapfe_model_create(mesh, &mopt, &mo));
  assert_ok(flapfe_model_assemble(mo));
  assert_ok(flapfe_model_setup_rotation(mo, geometry == FLAPFE_GEOMETRY_LINEAR
                                                ? FLAPFE_STIFFENING_MEMBRANE
                                                : FLAPFE_STIFFENING_NONE));
  flapfe_kinematics *base = NULL, *kin = NULL;
  const flapfe_harmonic h = {sizeof(flapfe_harmonic), f, 30 * PI / 180, 0.0, 0.0,
                             30 * PI / 180, PI / 2, 0.0};
  assert_ok(flapfe_kinematics_create_harmonic(&h, &base));
  assert_ok(flapfe_kinematics_create_ramped(base, 2.0 / f, &kin));
  flapfe_integrator *it = NULL;
  assert_ok(flapfe_integrator_create(mo, kin, NULL, NULL, &it));
  /* the tip's leading- and trailing-edge nodes: the largest x, the least
   * and the largest y there */
  const size_t nn = flapfe_mesh_node_count(mesh), n = flapfe_model_dof_count(mo);
  double xmax = -1.0, ylo = 1e9, yhi = -1e9;
  size_t le = 0, te = 0, wle, wte;
  for (size_t k = 0; k < nn; ++k) {
    double xy[2];
    assert_ok(flapfe_mesh_node_xy(mesh, k, xy));
    xmax = fmax(xmax, xy[0]);
  }
  for (size_t k = 0; k < nn; ++k) {
    double xy[2];
    assert_ok(flapfe_mesh_node_xy(mesh, k, xy));
    if (xy[0] < xmax - 1e-9) continue;
    if (xy[1] < ylo) ylo = xy[1], le = k;
    if (xy[1] > yhi) yhi = xy[1], te = k;
  }
  assert_ok(flapfe_model_dof_index(mo, le, FLAPFE_DOF_W, &wle));
  assert_ok(flapfe_model_dof_index(mo, te, FLAPFE_DOF_W, &wte));
  double *q = calloc(n, sizeof *q);
  const int spc = 400, steps = (int)(cycles * spc + 0.5);
  const double dt = 1.0 / f / spc;
  windows w;
  memset(&w, 0, sizeof w);
  for (int s = 1; s <= steps; ++s) {
    assert_ok(flapfe_integrator_step(it, dt));
    flapfe_root_loads L = FLAPFE_ROOT_LOADS_INIT;
    assert_ok(flapfe_integrator_root_loads(it, NULL, &L));
    assert_ok(flapfe_integrator_state(it, q, NULL, NULL, n));
    track(&w.all, q[wle], q[wte], L.total[2], L.total[4]);
    if (s <= spc) track(&w.first, q[wle], q[wte], L.total[2], L.total[4]);
  }
  const peaks p = w.all;
  flapfe_step_stats ss = FLAPFE_STEP_STATS_INIT;
  assert_ok(flapfe_integrator_step_stats(it, &ss));
  printf("    %s %.1f Hz: %zu steps (%zu halvings), peaks LE %.3f mm, TE %.3f mm, Fz %.1f mN, "
         "My %.3f mN m\n", geometry == FLAPFE_GEOMETRY_LINEAR ? "linear" : "von Karman", f,
         ss.steps, ss.cut_backs, 1e3 * p.le, 1e3 * p.te, 1e3 * p.fz, 1e3 * p.my);
  free(q);
  flapfe_integrator_free(it);
  flapfe_kinematics_free(kin), flapfe_kinematics_free(base);
  flapfe_model_free(mo), flapfe_mesh_free(mesh);
  return w;
}

/* CalculiX's peaks (refine r: each wing cell split r x r in-plane; r = 3 at
 * 7 Hz, 2 at 11.6 Hz, where refine 3 takes over an hour; increments of at
 * most the library's step, cut back by ccx where they do not converge), over
 * the first cycle and over the first three. */
typedef struct reference {
  double f;
  peaks first, all;
} reference;

static const reference REFS[2] = {
    {7.0, {3.4557e-3, 4.2927e-3, 6.9888e-2, 4.3994e-3}, {8.2717e-3, 9.3704e-3, 0.14796, 1.0005e-2}},
    {11.6, {1.4496e-2, 1.7116e-2, 0.29188, 1.8595e-2}, {2.3753e-2, 2.7460e-2, 2.1683, 3.0653e-2}},
};

/* TOL: the reference's own mesh error. Refining it moved its 7 Hz peaks
 * (LE, TE, Fz, My over three cycles) by 4.6, 12.7, 10, 7 % from 1 to 2 and by
 * 2.9, 2.3, 0.4, 0.5 % from 2 to 3 (converging as h^2: its remaining error at
 * refine 3 about 0.8 of the last change, at refine 2 several per cent), and
 * its 11.6 Hz ones by 1.6, 6.7, -, 1.0 % from 1 to 2; so 10 % = the issue's
 * 5 % plus the refine-2 reference's error. Measured (0.8.0), three cycles:
 * 7 Hz (refine 3) LE +5.0 %, TE -4.7 %, My -1.2 % (Fz +5.3 %); 11.6 Hz
 * (refine 2) LE +7.5 %, TE -3.4 %, My +3.8 %; over the first cycle all four
 * within 6.1 %. Not asserted: Fz over three cycles. Undamped, the root shear
 * carries step-scale oscillation in both codes once the Mylar panels snap
 * (the library's force summation shows the same as its reactions, so it is
 * the model's own response, not penalty noise), and its peak is no stable
 * measure: CalculiX's is 0.50 N on refine 1 and 2.17 N (a spike at one of
 * its cut-backs) on refine 2 at 11.6 Hz, the library's 0.90 N; at 7 Hz,
 * where neither snaps, they agree to 5.7 %. */
#define TOL 0.10

static void assert_peak(const char *what, double f, const char *window, double got, double ref) {
  char name[200];
  snprintf(name, sizeof name, "insect wing %.1f Hz in vacuum, undamped, von Karman: %s, %s", f,
           what, window);
  assert_rel_v(name, f < 10.0 ? "CalculiX NLGEOM *DYNAMIC, C3D8I bricks, refine 3 "
                              "(scripts/reference/insect_wing_dynamic_ccx.py)"
                            : "CalculiX NLGEOM *DYNAMIC, C3D8I bricks, refine 2 "
                              "(scripts/reference/insect_wing_dynamic_ccx.py)",
               got, ref, TOL);
}

static void check(const reference *r) {
  const windows vk = run(r->f, FLAPFE_GEOMETRY_VON_KARMAN, 3.0);
  const windows lin = run(r->f, FLAPFE_GEOMETRY_LINEAR, 3.0);
  printf("    linear / CalculiX over three cycles: LE %.3f, TE %.3f, Fz %.3f, My %.3f\n",
         lin.all.le / r->all.le, lin.all.te / r->all.te, lin.all.fz / r->all.fz,
         lin.all.my / r->all.my);
  printf("    von Karman / CalculiX over three cycles: Fz %.3f (not asserted)\n",
         vk.all.fz / r->all.fz);
  assert_peak("peak LE-tip w", r->f, "first cycle", vk.first.le, r->first.le);
  assert_peak("peak TE-tip w", r->f, "first cycle", vk.first.te, r->first.te);
  assert_peak("peak root Fz", r->f, "first cycle", vk.first.fz, r->first.fz);
  assert_peak("peak root My", r->f, "first cycle", vk.first.my, r->first.my);
  assert_peak("peak LE-tip w", r->f, "three cycles", vk.all.le, r->all.le);
  assert_peak("peak TE-tip w", r->f, "three cycles", vk.all.te, r->all.te);
  assert_peak("peak root My", r->f, "three cycles", vk.all.my, r->all.my);
}

static void at_7_hz(void **state) {
  (void)state;
  if (test_sanitized()) skip(); /* a long run: the release builds check it */
  check(&REFS[0]);
}

static void at_11_6_hz(void **state) {
  (void)state;
  if (test_sanitized()) skip(); /* a long run: the release builds check it */
  check(&REFS[1]);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(at_7_hz),
      cmocka_unit_test(at_11_6_hz),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
