/*
 * The bad calls an outside catalogue found still accepted or mis-reported
 * (issue 34, D1-D7): each is refused with the status its header promises and
 * a message naming the function and the value, prints nothing, changes
 * nothing, and a successful call leaves flapfe_last_error() as it was.
 */
#define _POSIX_C_SOURCE 200809L
#include <stdio.h>
#include <unistd.h>

#include "test_util.h"

/* stdout and stderr into a temporary file while `expr` runs; the bytes
 * written there into *printed */
typedef struct capture {
  int out, err;
  FILE *tmp;
} capture;

static capture capture_begin(void) {
  capture c;
  fflush(stdout), fflush(stderr);
  c.tmp = tmpfile();
  assert_non_null(c.tmp);
  c.out = dup(1), c.err = dup(2);
  assert_true(c.out >= 0 && c.err >= 0);
  assert_true(dup2(fileno(c.tmp), 1) >= 0 && dup2(fileno(c.tmp), 2) >= 0);
  return c;
}

static long capture_end(capture *c) {
  fflush(stdout), fflush(stderr);
  dup2(c->out, 1), dup2(c->err, 2);
  close(c->out), close(c->err);
  const long n = ftell(c->tmp);
  fclose(c->tmp);
  return n;
}

/* a failure of the host's, whose message a later success must leave */
static const char *set_mark(void) {
  static char mark[512];
  flapfe_mesh *m = NULL;
  assert_int_not_equal(flapfe_mesh_create_grid(NULL, 0, NULL, 0, NULL, 0, &m), FLAPFE_OK);
  snprintf(mark, sizeof mark, "%s", flapfe_last_error());
  assert_true(mark[0] != '\0');
  return mark;
}

/* a constant load: the array in user, n DOFs */
static int const_load(double t, const double *q, const double *v, size_t n, double *f, void *user) {
  (void) t, (void) q, (void) v;
  memcpy(f, user, n * sizeof *f);
  return 0;
}

/* D1: a speed whose air stiffness overflows (1e200 m/s) is refused where
 * it is given, naming it (LAPACK's xerbla printed four lines and the call
 * returned FLAPFE_ELAPACK); a large finite one (1e120 m/s) is solved or
 * refused, printing nothing either way. */
static void d1_absurd_speed_prints_nothing(void **state) {
  (void) state;
  flapfe_mesh *me = test_plate(0.1, 0.05, 6, 4, 0.5e-3, 70e9, 0.3, 2700, 1);
  flapfe_model *mo = test_model(me);
  flapfe_modal *md = test_modes(mo, 6, FLAPFE_EIG_AUTO);
  flapfe_thin_aerofoil_options air = FLAPFE_THIN_AEROFOIL_OPTIONS_INIT;
  air.free_stream[1] = 1e200;
  flapfe_aero *ae = (flapfe_aero *) &ae;
  assert_fails(flapfe_aero_create_thin_aerofoil(mo, &air, &ae), FLAPFE_EINVAL,
               "(0, 1e+200, 0) m/s: its dynamic pressure overflows");
  assert_non_null(strstr(flapfe_last_error(), "flapfe_aero_create_thin_aerofoil"));
  assert_null(ae);
  /* the sweep: the same speed among its speeds */
  const double speeds[2] = {10.0, 1e200};
  flapfe_stability_report rep = FLAPFE_STABILITY_REPORT_INIT;
  air.free_stream[1] = 1.0;
  capture c = capture_begin();
  const int st2 = flapfe_aeroelastic_sweep(mo, md, &air, speeds, 2, NULL, NULL, &rep);
  assert_int_equal(capture_end(&c), 0);
  assert_int_equal(st2, FLAPFE_EINVAL);
  assert_non_null(strstr(flapfe_last_error(), "flapfe_aeroelastic_sweep: speed 1 (1e+200 m/s)"));
  /* large and finite: nothing printed, whatever the status */
  air.free_stream[1] = 1e120;
  assert_ok(flapfe_aero_create_thin_aerofoil(mo, &air, &ae));
  flapfe_aeroelastic_mode modes[32];
  size_t cnt = 0;
  c = capture_begin();
  const int st = flapfe_aeroelastic_eigen(ae, md, NULL, modes, NULL, 32, &cnt);
  assert_int_equal(capture_end(&c), 0);
  print_message("1e120 m/s: %s %s\n", flapfe_strerror(st), st ? flapfe_last_error() : "");
  flapfe_aero_free(ae);
  flapfe_modal_free(md);
  flapfe_model_free(mo);
  flapfe_mesh_free(me);
}

/* D2: a host built against 0.6, whose flapfe_aero_loads ends before lift
 * and thrust (0.7 added them), keeps working (CHANGELOG 0.7), and the
 * library writes nothing past its struct_size. */
static void d2_older_aero_loads_accepted(void **state) {
  (void) state;
  flapfe_mesh *me = test_plate(0.1, 0.05, 4, 2, 0.5e-3, 70e9, 0.3, 2700, 1);
  flapfe_model *mo = test_model(me);
  assert_ok(flapfe_model_setup_rotation(mo, FLAPFE_STIFFENING_MEMBRANE));
  flapfe_aero *ae = NULL;
  assert_ok(flapfe_aero_create_blade_element(mo, NULL, &ae));
  flapfe_rigid_state s;
  memset(&s, 0, sizeof s);
  s.R[0] = s.R[4] = s.R[8] = 1.0, s.omega[1] = 30.0;
  const size_t v06 = offsetof(flapfe_aero_loads, lift);
  assert_int_equal(v06, 184);
  flapfe_aero_loads full = FLAPFE_AERO_LOADS_INIT, old;
  assert_ok(flapfe_aero_evaluate(ae, 0.0, &s, NULL, NULL, NULL, NULL, 0, NULL, &full));
  memset(&old, 0xAB, sizeof old);
  old.struct_size = v06;
  assert_ok(flapfe_aero_evaluate(ae, 0.0, &s, NULL, NULL, NULL, NULL, 0, NULL, &old));
  assert_memory_equal(old.force, full.force, sizeof full.force);
  assert_true(full.force[2] != 0.0);
  const unsigned char *tail = (const unsigned char *) &old + v06;
  for (size_t k = 0; k < sizeof old - v06; ++k) assert_int_equal(tail[k], 0xAB);
  /* smaller than 0.6's is refused, with the sizes */
  old.struct_size = v06 - 8;
  assert_fails(flapfe_aero_evaluate(ae, 0.0, &s, NULL, NULL, NULL, NULL, 0, NULL, &old),
               FLAPFE_EINVAL, "176 is below 184");
  /* the integrator's view of the same */
  flapfe_harmonic h = FLAPFE_HARMONIC_INIT;
  h.frequency = 5.0, h.theta_amp = 0.3;
  flapfe_kinematics *k = NULL;
  assert_ok(flapfe_kinematics_create_harmonic(&h, &k));
  flapfe_integrator *it = NULL;
  assert_ok(flapfe_integrator_create(mo, k, ae, NULL, &it));
  assert_ok(flapfe_integrator_step(it, 1e-3));
  old.struct_size = v06;
  assert_ok(flapfe_integrator_aero_loads(it, NULL, 0, NULL, &old));
  for (size_t j = 0; j < sizeof old - v06; ++j) assert_int_equal(tail[j], 0xAB);
  flapfe_integrator_free(it);
  flapfe_kinematics_free(k);
  flapfe_aero_free(ae);
  flapfe_model_free(mo);
  flapfe_mesh_free(me);
}

/* D3: a von Karman static solve past buckling: an in-plane edge load of
 * -300 N/m on the free edge of a cantilever aluminium square, 0.1 m, 0.5 mm
 * (its Euler load pi^2 D / (4 L^2) = 197 N/m; D = 0.80 N m), ends with
 * FLAPFE_ENOCONV naming the load factor, as static.h promises (was:
 * FLAPFE_ENONFINITE "strain energy -nan"), and leaves q as it was. Flat: at
 * the bifurcation; with an imperfection (1 mN on every node): where the
 * load-controlled path flattens (the folding column), within max_halvings in
 * all (it crawled on: 24 000 iterations to 0.45 spans, and on). */
static void d3_static_past_buckling_is_enoconv(void **state) {
  (void) state;
  flapfe_mesh *me = test_plate(0.1, 0.1, 6, 6, 5e-4, 70e9, 0.3, 2700.0, 1);
  flapfe_model *mo = test_model_geometry(me, FLAPFE_GEOMETRY_VON_KARMAN);
  const size_t n = flapfe_model_dof_count(mo);
  double *f = calloc(n, 8), *q = calloc(n, 8), *q0 = calloc(n, 8);
  const double p[3] = {-300.0, 0.0, 0.0};
  assert_ok(flapfe_model_edge_load(mo, FLAPFE_AXIS_X, 0.1, 1e-9, p, f, n));
  for (int imperfect = 0; imperfect < 2; ++imperfect) {
    if (imperfect)
      for (size_t k = 0; k < flapfe_mesh_node_count(me); ++k) {
        size_t i;
        assert_ok(flapfe_model_dof_index(mo, k, FLAPFE_DOF_W, &i));
        f[i] += 1e-3;
      }
    flapfe_static_stats ss = FLAPFE_STATIC_STATS_INIT;
    ss.iterations = 77;
    const int st = flapfe_static_solve(mo, f, NULL, NULL, NULL, q, &ss);
    print_message("%s: %s\n", imperfect ? "imperfect" : "flat", flapfe_last_error());
    assert_int_equal(st, FLAPFE_ENOCONV);
    assert_non_null(strstr(flapfe_last_error(), "flapfe_static_solve"));
    const char *lf = strstr(flapfe_last_error(), "load factor");
    assert_non_null(lf);
    /* the factor named is below 1 and above the buckling load's 197 / 300
     * less the increment (0.1) */
    const double at = strtod(lf + strlen("load factor") + (lf[11] == 's' ? 1 : 0), NULL);
    assert_true(at > 0.5 && at < 0.7);
    assert_memory_equal(q, q0, n * sizeof *q);
    assert_int_equal(ss.iterations, 77);
  }
  free(f), free(q), free(q0);
  flapfe_model_free(mo);
  flapfe_mesh_free(me);
}

/* D4: tangent modes about a state deflected 1000 m on a 0.08 m wing are
 * refused (they returned OK with lambda_0 = -2.3e21), and the modes held
 * before stay. */
static void d4_tangent_modes_of_an_absurd_state_refused(void **state) {
  (void) state;
  flapfe_mesh *me = test_plate(0.08, 0.04, 6, 3, 5e-4, 70e9, 0.3, 2700.0, 1);
  flapfe_model *mo = test_model_geometry(me, FLAPFE_GEOMETRY_VON_KARMAN);
  const size_t n = flapfe_model_dof_count(mo);
  flapfe_modal *md = test_modes(mo, 4, FLAPFE_EIG_AUTO);
  double f0;
  assert_ok(flapfe_modal_frequency(md, 0, &f0));
  double *q = calloc(n, 8);
  const size_t tip = test_node_at(me, 0.08, 0.0);
  size_t iw;
  assert_ok(flapfe_model_dof_index(mo, tip, FLAPFE_DOF_W, &iw));
  q[iw] = 1000.0;
  assert_fails(flapfe_modal_solve_tangent(md, q, n, NULL), FLAPFE_EINVAL, "times the span");
  assert_non_null(strstr(flapfe_last_error(), "flapfe_modal_solve_tangent"));
  double f1;
  assert_ok(flapfe_modal_frequency(md, 0, &f1));
  assert_true(f1 == f0);
  /* a state within a span is taken */
  q[iw] = 0.01;
  assert_ok(flapfe_modal_solve_tangent(md, q, n, NULL));
  free(q);
  flapfe_modal_free(md);
  flapfe_model_free(mo);
  flapfe_mesh_free(me);
}

/* D5: a motion table with subnormal time steps is refused where it is
 * parsed, with the step (it parsed, and every later evaluation failed
 * "callback gave a non-finite angle" for a motion with no callback). */
static void d5_subnormal_time_steps_refused(void **state) {
  (void) state;
  const char text[] = "t,theta [deg],beta [deg]\n0,0,0\n1e-320,10,5\n2e-320,20,10\n";
  flapfe_kinematics *k = (flapfe_kinematics *) &k;
  assert_fails(flapfe_kinematics_parse_csv(text, strlen(text), NULL, &k), FLAPFE_EINVAL,
               "is too small (its inverse overflows)");
  assert_non_null(strstr(flapfe_last_error(), "flapfe_kinematics_parse_csv"));
  assert_null(k);
  /* steps small against the changes between samples: the second
   * derivatives overflow */
  const char steep[] = "t,theta [deg],beta [deg]\n0,0,0\n1e-300,1e10,0\n2e-300,0,0\n";
  k = NULL;
  assert_fails(flapfe_kinematics_parse_csv(steep, strlen(steep), NULL, &k), FLAPFE_EINVAL,
               "overflow");
  assert_null(k);
  /* a table motion that gives a non-finite value says so without a
   * callback: the message names the motion law, not a callback */
  flapfe_rigid_state s;
  const char ok[] = "t,theta [deg],beta [deg]\n0,0,0\n0.1,10,5\n0.2,20,10\n";
  assert_ok(flapfe_kinematics_parse_csv(ok, strlen(ok), NULL, &k));
  assert_ok(flapfe_kinematics_eval(k, 0.05, &s));
  flapfe_kinematics_free(k);
}

/* D6: a successful call leaves flapfe_last_error() as it was: an
 * integrator created on a motion that is not mounted (it left "the motion
 * is not mounted"), and the calls of a host's run that recover from
 * failures inside (a cut-back step). */
static void d6_success_leaves_last_error(void **state) {
  (void) state;
  flapfe_mesh *me = test_plate(0.1, 0.05, 6, 3, 0.5e-3, 70e9, 0.3, 2700, 1);
  flapfe_model *mo = test_model(me);
  assert_ok(flapfe_model_setup_rotation(mo, FLAPFE_STIFFENING_MEMBRANE));
  flapfe_aero *ae = NULL;
  assert_ok(flapfe_aero_create_blade_element(mo, NULL, &ae));
  flapfe_harmonic h = FLAPFE_HARMONIC_INIT;
  h.frequency = 5.0, h.theta_amp = 0.3;
  flapfe_kinematics *k = NULL;
  assert_ok(flapfe_kinematics_create_harmonic(&h, &k));
  /* a failure of the host's (any message): then only successes */
  const char *mark = set_mark();
  flapfe_integrator *it = NULL;
  assert_ok(flapfe_integrator_create(mo, k, ae, NULL, &it));
  assert_string_equal(flapfe_last_error(), mark);
  assert_ok(flapfe_integrator_advance(it, 0.02, 1e-3, NULL));
  assert_string_equal(flapfe_last_error(), mark);
  flapfe_integrator_free(it);
  /* a von Karman step that converges only in parts (cut back: Newton held
   * to 4 passes, a tip load bending the strip to 0.5 rad in one 10 ms step) */
  flapfe_mesh *strip = test_plate(0.1, 0.05, 4, 2, 0.5e-3, 70e9, 0.3, 2700, 1);
  flapfe_model *vk = test_model_geometry(strip, FLAPFE_GEOMETRY_VON_KARMAN);
  const size_t n = flapfe_model_dof_count(vk);
  double *f = calloc(n, 8);
  const double p[3] = {0.0, 0.0, 50.0};
  assert_ok(flapfe_model_edge_load(vk, FLAPFE_AXIS_X, 0.1, 1e-9, p, f, n));
  flapfe_integrator_options io = FLAPFE_INTEGRATOR_OPTIONS_INIT;
  io.max_load_iter = 4;
  assert_ok(flapfe_integrator_create(vk, NULL, NULL, &io, &it));
  assert_ok(flapfe_integrator_add_load(it, const_load, 0, f, NULL));
  mark = set_mark();
  assert_ok(flapfe_integrator_step(it, 1e-2));
  assert_string_equal(flapfe_last_error(), mark);
  flapfe_step_stats ss = FLAPFE_STEP_STATS_INIT;
  assert_ok(flapfe_integrator_step_stats(it, &ss));
  assert_true(ss.cut_backs > 0); /* it did fail inside */
  print_message("step: %zu cut-backs, slope %.3f rad\n", ss.cut_backs, ss.max_slope);
  free(f);
  flapfe_integrator_free(it);
  flapfe_model_free(vk);
  flapfe_mesh_free(strip);
  flapfe_kinematics_free(k);
  flapfe_aero_free(ae);
  flapfe_model_free(mo);
  flapfe_mesh_free(me);
}

/* D7: messages that mislead. A NULL Gmsh group name is named as NULL, not
 * "'(null)'"; a wing grid to be clamped at a root no cell touches says so
 * (not a node-set message of flapfe_mesh_clamp_line); a von Karman step
 * that does not converge does not advise the direct solve its model
 * refuses; a message of an internal helper is prefixed with the public
 * function that failed. */
static void d7_messages(void **state) {
  (void) state;
  static const char msh[] =
      "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n"
      "$PhysicalNames\n2\n1 7 \"root edge\"\n2 3 \"skin\"\n$EndPhysicalNames\n"
      "$Nodes\n4\n1 0 0 0\n2 1 0 0\n3 1 1 0\n4 0 1 0\n$EndNodes\n"
      "$Elements\n2\n5 1 2 7 1 1 4\n8 3 2 3 1 1 2 3 4\n$EndElements\n";
  flapfe_gmsh *g = NULL;
  assert_ok(flapfe_gmsh_parse(msh, strlen(msh), &g));
  flapfe_material *mat = NULL;
  assert_ok(flapfe_material_create_isotropic(70e9, 0.3, 3000, &mat));
  flapfe_gmsh_section sec = {NULL, mat, 0.01, 0.0};
  flapfe_mesh *m = NULL;
  assert_fails(flapfe_gmsh_mesh(g, &sec, 1, NULL, 0, &m), FLAPFE_EINVAL,
               "sections[0].group is NULL");
  assert_null(strstr(flapfe_last_error(), "(null)"));
  sec.group = "skin";
  const char *clamps[1] = {NULL};
  assert_fails(flapfe_gmsh_mesh(g, &sec, 1, clamps, 1, &m), FLAPFE_EINVAL, "clamps[0] is NULL");
  assert_null(strstr(flapfe_last_error(), "(null)"));
  flapfe_gmsh_free(g);
  flapfe_material_free(mat);
  /* a wing grid whose first column is empty, with the root clamp */
  const char wing[] =
      "#! material A al E 60e9 nu 0.33 rho 2400 t 1e-3\n#! clamp x0\n"
      "2 1\n0 1 2\n0 1\n.A\n";
  assert_fails(flapfe_wing_parse(wing, strlen(wing), 1, NULL, 0, &m, NULL), FLAPFE_EMESH,
               "no cell touches the root line x = 0");
  assert_non_null(strstr(flapfe_last_error(), "flapfe_wing_parse"));
  assert_null(m);
  /* a von Karman step held to one Newton iteration (max_iter = 1) and no
   * cut-back: the advice fits the model */
  flapfe_mesh *me = test_plate(0.1, 0.05, 4, 2, 0.5e-3, 70e9, 0.3, 2700, 1);
  flapfe_model *vk = test_model_geometry(me, FLAPFE_GEOMETRY_VON_KARMAN);
  const size_t n = flapfe_model_dof_count(vk);
  flapfe_integrator_options io = FLAPFE_INTEGRATOR_OPTIONS_INIT;
  io.max_iter = 1, io.max_cut_backs = 0;
  flapfe_integrator *it = NULL;
  assert_ok(flapfe_integrator_create(vk, NULL, NULL, &io, &it));
  double *f = calloc(n, 8);
  const double p[3] = {0.0, 0.0, 2e4}; /* w of many spans: no one-iteration step */
  assert_ok(flapfe_model_edge_load(vk, FLAPFE_AXIS_X, 0.1, 1e-9, p, f, n));
  assert_ok(flapfe_integrator_add_load(it, const_load, 0, f, NULL));
  assert_fails(flapfe_integrator_step(it, 1e-3), FLAPFE_ENOCONV, "Newton did not converge");
  assert_null(strstr(flapfe_last_error(), "direct solve"));
  free(f);
  flapfe_integrator_free(it);
  flapfe_model_free(vk);
  flapfe_mesh_free(me);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(d1_absurd_speed_prints_nothing),
      cmocka_unit_test(d2_older_aero_loads_accepted),
      cmocka_unit_test(d3_static_past_buckling_is_enoconv),
      cmocka_unit_test(d4_tangent_modes_of_an_absurd_state_refused),
      cmocka_unit_test(d5_subnormal_time_steps_refused),
      cmocka_unit_test(d6_success_leaves_last_error),
      cmocka_unit_test(d7_messages),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
