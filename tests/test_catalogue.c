/*
 * The bad-input catalogue: every fallible public function called with a NULL
 * handle or output and with a representative bad value, each case checking
 * the status and a word of the detail (which must name the public function or
 * the argument). Run under ASan/UBSan in CI: no crash, leak or undefined
 * behaviour on any of them.
 */
#include <float.h>

#include "test_util.h"

typedef struct fx {
  flapfe_material *mat;
  flapfe_mesh *mesh;
  flapfe_model *model, *bare; /* bare: created, not assembled */
  flapfe_modal *modal;
  flapfe_kinematics *kin;
  flapfe_integrator *integ;
  flapfe_aero *aero;
  double *v; /* dof-length scratch */
  size_t n;
} fx;

static fx F; /* the fixture of this test program (test code, not the library) */

typedef struct bad {
  const char *name;
  int (*call)(void);
  int status;
  const char *word;
} bad;

static double zero3[3] = {0, 0, 0}, one3[3] = {0, 1, 0};
static flapfe_rigid_state S0;
/* outputs of the creation cases: a failed create must leave them NULL */
static flapfe_material *DMAT;
static flapfe_mesh *DME;
static flapfe_model *DM;
static flapfe_modal *DMD;
static flapfe_kinematics *DK;
static flapfe_integrator *DI;
static flapfe_aero *DA;
static flapfe_root_loads RL = FLAPFE_ROOT_LOADS_INIT;
static flapfe_aero_loads AL = FLAPFE_AERO_LOADS_INIT;
static flapfe_cycle_peaks CP = FLAPFE_CYCLE_PEAKS_INIT;
static flapfe_step_stats SS = FLAPFE_STEP_STATS_INIT;
static double *NANV; /* a dof-length vector with a NaN */
static int catalogue_load(double t, const double *q, const double *v, size_t n, double *f,
                          void *user) {
  (void)t, (void)q, (void)v, (void)n, (void)f, (void)user;
  return 0;
}
static int ok_cb(double t, flapfe_flap_pitch *o, void *u) { (void)t, (void)u; memset(o, 0, sizeof *o); return 0; }
static int ok_load(double t, const double *q, const double *v, size_t n, double *f, void *u) {
  (void)t, (void)q, (void)v, (void)n, (void)f, (void)u;
  return 0;
}

#define C(nm, expr) static int nm(void) { return (expr); }
C(mat_null_out, flapfe_material_create_isotropic(70e9, 0.3, 3000, NULL))
C(mat_nu, flapfe_material_create_isotropic(70e9, 0.6, 3000, &DMAT))
C(mat_rho, flapfe_material_create_orthotropic(70e9, 10e9, 0.3, 5e9, -1, &DMAT))
C(mat_q_null, flapfe_material_q(NULL, F.v))
C(mat_density_null, flapfe_material_density(F.mat, NULL))
C(section_h, flapfe_section_abd(F.mat, -1.0, 0.0, F.v, F.v, F.v, NULL))
C(mesh_create_null, flapfe_mesh_create(NULL, 4, NULL, 1, NULL))
C(mesh_create_bad_index, flapfe_mesh_create((const double[8]){0, 0, 1, 0, 1, 1, 0, 1}, 4,
                                             (const size_t[4]){0, 1, 2, 7}, 1, &DME))
C(grid_where_null, flapfe_mesh_create_grid_where((const double[2]){0, 1}, 2, (const double[2]){0, 1}, 2, NULL, NULL, &DME))
C(mesh_xy_range, flapfe_mesh_node_xy(F.mesh, 100000, F.v))
C(mesh_nodes_range, flapfe_mesh_element_nodes(F.mesh, 100000, (size_t[4]){0}))
C(mesh_bbox_null, flapfe_mesh_bbox(F.mesh, NULL))
C(mesh_section_range, flapfe_mesh_set_section(F.mesh, 100000, F.mat, 1e-3, 0.0))
C(mesh_section_mat, flapfe_mesh_set_section(F.mesh, 0, NULL, 1e-3, 0.0))
C(mesh_elem_section_range, flapfe_mesh_element_section(F.mesh, 100000, NULL, NULL, NULL))
C(mesh_find_axis, flapfe_mesh_find_nodes_on_line(F.mesh, (flapfe_axis)7, 0.0, 1e-9, NULL, 0, (size_t[1]){0}))
C(mesh_find_where_null, flapfe_mesh_find_nodes_where(F.mesh, NULL, NULL, NULL, 0, (size_t[1]){0}))
C(mesh_clamp_range, flapfe_mesh_clamp_nodes(F.mesh, (const size_t[1]){100000}, 1))
C(mesh_clamp_line_nan, flapfe_mesh_clamp_line(F.mesh, FLAPFE_AXIS_X, NAN, 1e-9, NULL))
C(mesh_node_clamped_range, flapfe_mesh_node_clamped(F.mesh, 100000, (int[1]){0}))
C(model_create_null, flapfe_model_create(NULL, NULL, &DM))
C(model_assemble_null, flapfe_model_assemble(NULL))
C(model_dof_index_range, flapfe_model_dof_index(F.model, 100000, FLAPFE_DOF_W, (size_t[1]){0}))
C(model_dof_clamped_range, flapfe_model_dof_clamped(F.model, 1000000, (int[1]){0}))
C(model_penalty_bare, flapfe_model_penalty(F.bare, F.v))
C(model_export_band_ld, flapfe_model_export_band(F.model, FLAPFE_MATRIX_MASS, F.v, 1))
C(model_export_band_skew, flapfe_model_export_band(F.model, FLAPFE_MATRIX_GYROSCOPIC, F.v, 1000))
C(model_export_csr_cap, flapfe_model_export_csr(F.model, FLAPFE_MATRIX_MASS, (size_t[1]){0}, (size_t[1]){0}, F.v, 1, (size_t[1]){0}))
C(model_matvec_alias, flapfe_model_matvec(F.model, FLAPFE_MATRIX_MASS, F.v, F.v))
C(model_matvec_which, flapfe_model_matvec(F.model, (flapfe_matrix)42, F.v, F.v + 1))
C(model_rotation_method, flapfe_model_setup_rotation(F.model, (flapfe_stiffening)9))
C(model_set_state_bare, flapfe_model_set_state(F.bare, &S0))
C(model_inertial_len, flapfe_model_inertial_load(F.model, F.v, 1))
C(model_uniform_nan, flapfe_model_uniform_load(F.model, (const double[3]){0, 0, NAN}, 0, F.v, F.n))
C(model_resultants_null, flapfe_model_resultants(F.model, NULL, NULL, F.v))
C(model_mass_props_null, flapfe_model_mass_properties(F.model, NULL, NULL))
C(model_probe_off, flapfe_model_probe(F.model, F.v, 99.0, 0.0, F.v + 1))
C(model_vtk_name, flapfe_model_write_vtk(F.model, 1, (const char *const[1]){"a b"}, (const double *const[1]){F.v}, "/tmp/x.vtk"))
C(model_vtk_path, flapfe_model_write_vtk(F.model, 0, NULL, NULL, "/nonexistent/dir/x.vtk"))
C(modal_create_bare, flapfe_modal_create(NULL, NULL, &DMD))
C(modal_solve_null, flapfe_modal_solve(NULL))
C(modal_rotating_state, flapfe_modal_solve_rotating(F.modal))
C(modal_gyro_len, flapfe_modal_gyroscopic(F.modal, F.v, 0, NULL))
C(modal_mac_range, flapfe_modal_mac(F.modal, 99, F.v, F.n, F.v))
C(modal_sweep_other, flapfe_modal_sweep(F.modal, F.bare, one3, F.v, 1, F.v))
C(modal_eig_range, flapfe_modal_eigenvalue(F.modal, 99, F.v))
C(modal_freq_null, flapfe_modal_frequency(F.modal, 0, NULL))
C(modal_shape_len, flapfe_modal_shape(F.modal, 0, F.v, 1))
C(modal_project_k, flapfe_modal_project(F.modal, F.v, F.n, F.v, 99))
C(modal_kind_range, flapfe_modal_kind(F.modal, 99, (flapfe_mode_kind[1]){0}, NULL))
C(modal_eff_ref, flapfe_modal_effective_mass(F.modal, 0, (const double[3]){NAN, 0, 0}, F.v))
C(modal_vtk_path, flapfe_modal_write_vtk(F.modal, "/nonexistent/dir/m.vtk"))
C(kin_rate_axis, flapfe_kinematics_create_constant_rate(zero3, 1.0, &DK))
C(kin_spin_ts, flapfe_kinematics_create_spin_up(one3, 1.0, -1.0, &DK))
C(integ_add_load_flag, flapfe_integrator_add_load(F.integ, catalogue_load, 5, NULL, NULL))
C(uniform_load_flag, flapfe_model_uniform_load(F.model, zero3, 5, F.v, F.n))
C(grid_mesh_flag, flapfe_wing_grid_mesh(NULL, 1, NULL, 0, 5, &DME))
C(resultants_nan, flapfe_model_resultants(F.model, NANV, NULL, F.v))
C(matvec_nan, flapfe_model_matvec(F.model, FLAPFE_MATRIX_MASS, NANV, F.v))
C(to_inertial_nan, flapfe_loads_to_inertial(&S0, (const double[6]){0, NAN, 0, 0, 0, 0}, F.v))
C(vtk_field_nan, flapfe_model_write_vtk(F.model, 1, (const char *const[1]){"u"}, (const double *const[1]){NANV}, "/tmp/flapfe_nan.vtk"))
C(rayleigh_nan_ratio, flapfe_rayleigh_from_ratios(10, NAN, 20, 0.02, F.v, F.v + 1))
C(mac_nan_ref, flapfe_modal_mac(F.modal, 0, NANV, F.n, F.v))
C(hinge_nan_t, flapfe_kinematics_hinge_point(F.kin, NAN, F.v))
C(step_tiny_dt, flapfe_integrator_step(F.integ, 1e-310))
C(mount_far, flapfe_kinematics_create_mounted(F.kin, &(flapfe_mounting){sizeof(flapfe_mounting), {1e300, 0}, 0}, &DK))
C(qs_tiny_stream, flapfe_aero_create_quasi_steady(F.model, 1.2, (const double[3]){1e-300, 0, 0}, &DA))
C(kin_harmonic_nan, flapfe_kinematics_create_harmonic(&(flapfe_harmonic){sizeof(flapfe_harmonic), 10, 0, 0, 0, 0, NAN, 0}, &DK))
C(kin_harmonic_size, flapfe_kinematics_create_harmonic(&(flapfe_harmonic){0, 10, 0, 0, 0, 0, 0, 0}, &DK))
C(kin_mounting_size, flapfe_kinematics_mounting(F.kin, &(flapfe_mounting){4, {0, 0}, 0}))
C(kin_harmonic_f, flapfe_kinematics_create_harmonic(&(flapfe_harmonic){sizeof(flapfe_harmonic), -1, 0, 0, 0, 0, 0, 0}, &DK))
C(kin_fourier_n, flapfe_kinematics_create_fourier(1.0, 0, NULL, NULL, NULL, NULL, &DK))
C(kin_table_n, flapfe_kinematics_create_table(1.0, 1, (const double[1]){0}, (const double[1]){0}, &DK))
C(kin_fp_null, flapfe_kinematics_create_flap_pitch(NULL, NULL, NULL, &DK))
C(kin_rigid_null, flapfe_kinematics_create_rigid(NULL, NULL, NULL, &DK))
C(kin_ramp_t, flapfe_kinematics_create_ramped(F.kin, 0.0, &DK))
C(kin_eval_null, flapfe_kinematics_eval(NULL, 0.0, &S0))
C(kin_angles_null, flapfe_kinematics_angles(F.kin, 0.0, NULL))
C(kin_check_h, flapfe_kinematics_check(F.kin, 0.0, -1.0, NULL, NULL))
C(integ_create_bare, flapfe_integrator_create(F.bare, NULL, NULL, NULL, &DI))
C(integ_create_scheme, flapfe_integrator_create(F.model, NULL, NULL, &(flapfe_integrator_options){sizeof(flapfe_integrator_options), 7, 0.5, 0.25, 0.8, 0, 0, 0, 1e-12, 30, 1, 1e-10, 50, 1.0, 0, 6}, &DI))
C(integ_set_state_nan, flapfe_integrator_set_state(F.integ, NAN, NULL, NULL))
C(integ_step_dt, flapfe_integrator_step(F.integ, -1.0))
C(integ_state_len, flapfe_integrator_state(F.integ, F.v, NULL, NULL, 1))
C(integ_stats_null, flapfe_integrator_step_stats(NULL, &SS))
C(integ_stats_out_null, flapfe_integrator_step_stats(F.integ, NULL))
C(integ_stats_size, flapfe_integrator_step_stats(F.integ, &(flapfe_step_stats){0, 0, 0, 0, 0, 0.0, 0.0, 0.0, 0.0, 0, 0.0, 0, 0.0, 0.0, 0.0, 0, 0, 0, 0}))
C(integ_advance_past, flapfe_integrator_advance(F.integ, -1.0, 1e-3, NULL))
C(integ_advance_dt, flapfe_integrator_advance(F.integ, 1.0, NAN, NULL))
C(integ_advance_many, flapfe_integrator_advance(F.integ, 1.0, 1e-300, NULL))
C(integ_divergence_neg, flapfe_integrator_create(F.model, NULL, NULL, &(flapfe_integrator_options){sizeof(flapfe_integrator_options), 0, 0.5, 0.25, 0.8, 0, 0, 0, 1e-12, 30, 1, 1e-10, 50, -1.0, 0, 6}, &DI))
C(integ_adapt_rtol, flapfe_integrator_advance_adaptive(F.integ, 1.0, &(flapfe_step_control){sizeof(flapfe_step_control), 0.0, 0.0, 0.0, 0.0, 0.0, 0.9, 2.0, 0.2}, NULL))
C(integ_adapt_atol, flapfe_integrator_advance_adaptive(F.integ, 1.0, &(flapfe_step_control){sizeof(flapfe_step_control), 1e-4, NAN, 0.0, 0.0, 0.0, 0.9, 2.0, 0.2}, NULL))
C(integ_adapt_minmax, flapfe_integrator_advance_adaptive(F.integ, 1.0, &(flapfe_step_control){sizeof(flapfe_step_control), 1e-4, 0.0, 0.0, 1e-2, 1e-3, 0.9, 2.0, 0.2}, NULL))
C(integ_adapt_safety, flapfe_integrator_advance_adaptive(F.integ, 1.0, &(flapfe_step_control){sizeof(flapfe_step_control), 1e-4, 0.0, 0.0, 0.0, 0.0, 1.5, 2.0, 0.2}, NULL))
C(integ_adapt_shrink, flapfe_integrator_advance_adaptive(F.integ, 1.0, &(flapfe_step_control){sizeof(flapfe_step_control), 1e-4, 0.0, 0.0, 0.0, 0.0, 0.9, 2.0, 1.0}, NULL))
C(integ_adapt_size, flapfe_integrator_advance_adaptive(F.integ, 1.0, &(flapfe_step_control){8, 1e-4, 0.0, 0.0, 0.0, 0.0, 0.9, 2.0, 0.2}, NULL))
C(integ_adapt_past, flapfe_integrator_advance_adaptive(F.integ, -1.0, NULL, NULL))
C(integ_adapt_null, flapfe_integrator_advance_adaptive(NULL, 1.0, NULL, NULL))
C(integ_advance_size, flapfe_integrator_advance(F.integ, 1.0, 1e-3, &(flapfe_step_stats){3, 0, 0, 0, 0, 0.0, 0.0, 0.0, 0.0, 0, 0.0, 0, 0.0, 0.0, 0.0, 0, 0, 0, 0}))
C(integ_root_size, flapfe_integrator_root_loads(F.integ, NULL, &(flapfe_root_loads){8, {0}, {0}, {0}, {0}, {0}, {0}, 0.0, 0.0, 0.0, 0, 0}))
C(aero_eval_size, flapfe_integrator_aero_loads(F.integ, NULL, 0, NULL, &(flapfe_aero_loads){0, {0}, {0}, {0}, {{0}}, {0}, 0.0, 0.0, 0.0}))
C(integ_periodic_size, flapfe_integrator_run_periodic(F.integ, &(flapfe_periodic_options)FLAPFE_PERIODIC_OPTIONS_INIT, NULL, NULL, &(flapfe_cycle_peaks){0, 0, 0.0, {0}, {0}, {0}, {0}, {0}, 0.0, 0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0, 0}))
C(integ_add_load_null, flapfe_integrator_add_load(F.integ, NULL, 0, NULL, NULL))
C(integ_effective_part, flapfe_integrator_export_effective(F.integ, 1e-3, 9, F.v, 1000))
C(integ_root_ref, flapfe_integrator_root_loads(F.integ, (const double[3]){INFINITY, 0, 0}, &RL))
C(integ_vtk_path, flapfe_integrator_write_vtk(F.integ, "/nonexistent/dir/i.vtk"))
C(integ_rigid_null, flapfe_integrator_rigid_state(F.integ, NULL))
C(integ_aero_none, flapfe_integrator_aero_loads(F.integ, NULL, 0, NULL, &AL))
C(integ_periodic_period, flapfe_integrator_run_periodic(F.integ, &(flapfe_periodic_options){sizeof(flapfe_periodic_options), 0.0, 200, 0.01, 2, 40, NULL, 0.0, 1e-12}, NULL, NULL, &CP))
C(integ_periodic_ref_nan, flapfe_integrator_run_periodic(F.integ, &(flapfe_periodic_options){sizeof(flapfe_periodic_options), 0.01, 200, 0.01, 2, 40, (const double[3]){0, NAN, 0}, 0.0, 1e-12}, NULL, NULL, &CP))
C(integ_periodic_rtol, flapfe_integrator_run_periodic(F.integ, &(flapfe_periodic_options){sizeof(flapfe_periodic_options), 0.01, 200, 0.01, 2, 40, NULL, -1e-3, 1e-12}, NULL, NULL, &CP))
C(loads_inertial_null, flapfe_loads_to_inertial(NULL, F.v, F.v))
C(rayleigh_same_f, flapfe_rayleigh_from_ratios(2.0, 0.01, 2.0, 0.02, F.v, F.v + 1))
C(history_create_probe, flapfe_history_create(F.integ, 1, (const double[2]){99, 99}, NULL, "/tmp/h.csv", (flapfe_history *[1]){NULL}))
C(history_record_null, flapfe_history_record(NULL))
C(pvd_null, flapfe_write_pvd(0, NULL, NULL, NULL))
C(pvd_path, flapfe_write_pvd(0, NULL, NULL, "/nonexistent/dir/a.pvd"))
C(aero_pressure_fn, flapfe_aero_create_pressure(F.model, zero3, NULL, NULL, NULL, &DA))
C(aero_qs_rho, flapfe_aero_create_quasi_steady(F.model, -1.0, one3, &DA))
C(aero_qs_zero, flapfe_aero_create_quasi_steady(F.model, 1.2, zero3, &DA))
C(aero_be_fit, flapfe_aero_create_blade_element(F.model, &(flapfe_blade_element_options){sizeof(flapfe_blade_element_options), 1.2, {0, 0, 0}, 0.0, 9, FLAPFE_AERO_ALL, -1, NULL, NULL, NULL, 0, NULL, 0.5, {0, 1, 0}, {0, 0, 0}, 0}, &DA))
C(aero_be_terms, flapfe_aero_create_blade_element(F.model, &(flapfe_blade_element_options){sizeof(flapfe_blade_element_options), 1.2, {0, 0, 0}, 0.0, 0, 0, -1, NULL, NULL, NULL, 0, NULL, 0.5, {0, 1, 0}, {0, 0, 0}, 0}, &DA))
C(aero_be_edges, flapfe_aero_create_blade_element(F.model, &(flapfe_blade_element_options){sizeof(flapfe_blade_element_options), 1.2, {0, 0, 0}, 0.0, 0, 7, -1, NULL, NULL, NULL, 2, (const double[2]){1, 0}, 0.5, {0, 1, 0}, {0, 0, 0}, 0}, &DA))
C(aero_be_rot_cop, flapfe_aero_create_blade_element(F.model, &(flapfe_blade_element_options){sizeof(flapfe_blade_element_options), 1.2, {0, 0, 0}, 0.0, 0, 7, -1, NULL, NULL, NULL, 0, NULL, 1.5, {0, 1, 0}, {0, 0, 0}, 0}, &DA))
C(aero_be_up_zero, flapfe_aero_create_blade_element(F.model, &(flapfe_blade_element_options){sizeof(flapfe_blade_element_options), 1.2, {0, 0, 0}, 0.0, 0, 7, -1, NULL, NULL, NULL, 0, NULL, 0.5, {0, 0, 0}, {0, 0, 0}, 0}, &DA))
C(aero_be_forward_nan, flapfe_aero_create_blade_element(F.model, &(flapfe_blade_element_options){sizeof(flapfe_blade_element_options), 1.2, {0, 0, 0}, 0.0, 0, 7, -1, NULL, NULL, NULL, 0, NULL, 0.5, {0, 1, 0}, {NAN, 0, 0}, 0}, &DA))
C(aero_be_wagner, flapfe_aero_create_blade_element(F.model, &(flapfe_blade_element_options){sizeof(flapfe_blade_element_options), 1.2, {0, 0, 0}, 0.0, 0, 7, -1, NULL, NULL, NULL, 0, NULL, 0.5, {0, 1, 0}, {0, 0, 0}, 2}, &DA))
C(aero_ta_null, flapfe_aero_create_thin_aerofoil(F.model, NULL, &DA))
C(aero_ta_zero, flapfe_aero_create_thin_aerofoil(F.model, &(flapfe_thin_aerofoil_options)FLAPFE_THIN_AEROFOIL_OPTIONS_INIT, &DA))
C(aero_ta_wagner, flapfe_aero_create_thin_aerofoil(F.model, &(flapfe_thin_aerofoil_options){sizeof(flapfe_thin_aerofoil_options), 1.2, {0, 3, 0}, -1, 0.0, {0, -1, 0}, {0, 0, 0}}, &DA))
C(aero_ta_semichord, flapfe_aero_create_thin_aerofoil(F.model, &(flapfe_thin_aerofoil_options){sizeof(flapfe_thin_aerofoil_options), 1.2, {0, 3, 0}, 1, -0.01, {0, -1, 0}, {0, 0, 0}}, &DA))
C(aero_ta_size, flapfe_aero_create_thin_aerofoil(F.model, &(flapfe_thin_aerofoil_options){8, 1.2, {0, 3, 0}, 1, 0.0, {0, -1, 0}, {0, 0, 0}}, &DA))
C(aero_ta_up, flapfe_aero_create_thin_aerofoil(F.model, &(flapfe_thin_aerofoil_options){sizeof(flapfe_thin_aerofoil_options), 1.2, {0, 3, 0}, 1, 0.0, {0, 0, 0}, {0, 0, 0}}, &DA))
C(integ_lag_len, flapfe_integrator_set_lag_state(F.integ, F.v, 3))
C(integ_lag_get_null, flapfe_integrator_lag_state(NULL, F.v, 3))
C(aero_pressure_null, flapfe_aero_create_pressure(F.model, NULL, NULL, NULL, NULL, &DA))
C(aero_eval_null, flapfe_aero_evaluate(NULL, 0, NULL, NULL, NULL, NULL, NULL, 0, NULL, &AL))
C(aero_fit_host, flapfe_aero_fit_coefficients(FLAPFE_FIT_HOST, 0.1, F.v, F.v))
C(wing_parse_null, flapfe_wing_parse(NULL, 0, 1, NULL, 0, &DME, NULL))
C(wing_read_missing, flapfe_wing_read("/nonexistent/w.txt", 1, NULL, 0, &DME, NULL))
#undef C

static const bad cases[] = {
    {"material: NULL out", mat_null_out, FLAPFE_EINVAL, "out"},
    {"material: nu", mat_nu, FLAPFE_EMATERIAL, "nu"},
    {"orthotropic: rho", mat_rho, FLAPFE_EMATERIAL, "rho"},
    {"material_q: NULL", mat_q_null, FLAPFE_EINVAL, "mat"},
    {"material_density: NULL", mat_density_null, FLAPFE_EINVAL, "rho"},
    {"section_abd: h", section_h, FLAPFE_EMATERIAL, "h"},
    {"mesh_create: NULL", mesh_create_null, FLAPFE_EINVAL, "out"},
    {"mesh_create: index", mesh_create_bad_index, FLAPFE_EMESH, "7"},
    {"grid_where: keep", grid_where_null, FLAPFE_EINVAL, "keep"},
    {"mesh_node_xy: range", mesh_xy_range, FLAPFE_ERANGE, "100000"},
    {"mesh_element_nodes: range", mesh_nodes_range, FLAPFE_ERANGE, "100000"},
    {"mesh_bbox: NULL", mesh_bbox_null, FLAPFE_EINVAL, "bbox"},
    {"mesh_set_section: range", mesh_section_range, FLAPFE_ERANGE, "100000"},
    {"mesh_set_section: material", mesh_section_mat, FLAPFE_EINVAL, "mat"},
    {"mesh_element_section: range", mesh_elem_section_range, FLAPFE_ERANGE, "100000"},
    {"find_nodes_on_line: axis", mesh_find_axis, FLAPFE_EINVAL, "axis"},
    {"find_nodes_where: pred", mesh_find_where_null, FLAPFE_EINVAL, "pred"},
    {"clamp_nodes: range", mesh_clamp_range, FLAPFE_ERANGE, "100000"},
    {"clamp_line: NaN", mesh_clamp_line_nan, FLAPFE_EINVAL, "flapfe_mesh_clamp_line"},
    {"node_clamped: range", mesh_node_clamped_range, FLAPFE_ERANGE, "100000"},
    {"model_create: NULL", model_create_null, FLAPFE_EINVAL, "mesh"},
    {"model_assemble: NULL", model_assemble_null, FLAPFE_EINVAL, "model"},
    {"dof_index: range", model_dof_index_range, FLAPFE_ERANGE, "100000"},
    {"dof_clamped: range", model_dof_clamped_range, FLAPFE_ERANGE, "1000000"},
    {"penalty: not assembled", model_penalty_bare, FLAPFE_ESTATE, "not assembled"},
    {"export_band: ldab", model_export_band_ld, FLAPFE_EINVAL, "ldab"},
    {"export_band: skew", model_export_band_skew, FLAPFE_ESTATE, "flapfe_model_export_band"},
    {"export_csr: cap", model_export_csr_cap, FLAPFE_EINVAL, "cap"},
    {"matvec: overlap", model_matvec_alias, FLAPFE_EINVAL, "overlap"},
    {"matvec: matrix", model_matvec_which, FLAPFE_EINVAL, "unknown matrix"},
    {"setup_rotation: method", model_rotation_method, FLAPFE_EINVAL, "stiffening"},
    {"set_state: not set up", model_set_state_bare, FLAPFE_ESTATE, "flapfe_model_set_state"},
    {"inertial_load: len", model_inertial_len, FLAPFE_ESTATE, "flapfe_model_inertial_load"},
    {"uniform_load: NaN", model_uniform_nan, FLAPFE_EINVAL, "not finite"},
    {"resultants: NULL", model_resultants_null, FLAPFE_EINVAL, "'f'"},
    {"mass_properties: NULL", model_mass_props_null, FLAPFE_EINVAL, "out"},
    {"probe: off the wing", model_probe_off, FLAPFE_ERANGE, "no element"},
    {"write_vtk: name", model_vtk_name, FLAPFE_EINVAL, "white space"},
    {"write_vtk: path", model_vtk_path, FLAPFE_EIO, "cannot open"},
    {"modal_create: NULL model", modal_create_bare, FLAPFE_EINVAL, "model"},
    {"modal_solve: NULL", modal_solve_null, FLAPFE_EINVAL, "modal"},
    {"solve_rotating: not set up", modal_rotating_state, FLAPFE_ESTATE, "flapfe_modal_solve_rotating"},
    {"gyroscopic: not rotating", modal_gyro_len, FLAPFE_ESTATE, "flapfe_modal_gyroscopic"},
    {"mac: range", modal_mac_range, FLAPFE_ERANGE, "99"},
    {"sweep: other model", modal_sweep_other, FLAPFE_EINVAL, "model"},
    {"eigenvalue: range", modal_eig_range, FLAPFE_ERANGE, "99"},
    {"frequency: NULL", modal_freq_null, FLAPFE_EINVAL, "hz"},
    {"shape: len", modal_shape_len, FLAPFE_EINVAL, "len"},
    {"project: k", modal_project_k, FLAPFE_ERANGE, "99"},
    {"kind: range", modal_kind_range, FLAPFE_ERANGE, "99"},
    {"effective_mass: ref", modal_eff_ref, FLAPFE_EINVAL, "ref"},
    {"modal_write_vtk: path", modal_vtk_path, FLAPFE_EIO, "cannot open"},
    {"constant_rate: axis", kin_rate_axis, FLAPFE_EINVAL, "zero vector"},
    {"spin_up: t_s", kin_spin_ts, FLAPFE_EINVAL, "t_s"},
    {"add_load: flag", integ_add_load_flag, FLAPFE_EINVAL, "state_dependent = 5"},
    {"uniform_load: flag", uniform_load_flag, FLAPFE_EINVAL, "per_mass = 5"},
    {"wing_grid_mesh: flag", grid_mesh_flag, FLAPFE_EINVAL, "clamp_root = 5"},
    {"resultants: NaN", resultants_nan, FLAPFE_ENONFINITE, "f is not finite"},
    {"matvec: NaN", matvec_nan, FLAPFE_ENONFINITE, "x is not finite"},
    {"loads_to_inertial: NaN", to_inertial_nan, FLAPFE_ENONFINITE, "not finite"},
    {"model_write_vtk: NaN field", vtk_field_nan, FLAPFE_ENONFINITE, "field 'u'"},
    {"rayleigh: NaN ratio named", rayleigh_nan_ratio, FLAPFE_EINVAL, "damping ratios"},
    {"modal_mac: NaN reference", mac_nan_ref, FLAPFE_EINVAL, "not finite"},
    {"hinge_point: NaN t", hinge_nan_t, FLAPFE_EINVAL, "t = nan"},
    {"step: dt too small", step_tiny_dt, FLAPFE_EINVAL, "too small"},
    {"mounted: axis 1e300 m away", mount_far, FLAPFE_EINVAL, "more than 1000 m"},
    {"quasi_steady: |U| = 1e-300", qs_tiny_stream, FLAPFE_EINVAL, "nearly) zero"},
    {"harmonic: NaN parameter named", kin_harmonic_nan, FLAPFE_EINVAL, "beta_phase = nan"},
    {"harmonic: struct_size", kin_harmonic_size, FLAPFE_EINVAL, "struct_size"},
    {"mounting: output struct_size", kin_mounting_size, FLAPFE_EINVAL, "mounting->struct_size"},
    {"harmonic: f", kin_harmonic_f, FLAPFE_EINVAL, "flapfe_kinematics_create_harmonic"},
    {"fourier: n", kin_fourier_n, FLAPFE_EINVAL, "flapfe_kinematics_create_fourier"},
    {"table: n", kin_table_n, FLAPFE_EINVAL, "flapfe_kinematics_create_table"},
    {"flap_pitch: fn", kin_fp_null, FLAPFE_EINVAL, "fn"},
    {"rigid: fn", kin_rigid_null, FLAPFE_EINVAL, "fn"},
    {"ramped: t_ramp", kin_ramp_t, FLAPFE_EINVAL, "t_ramp"},
    {"kinematics_eval: NULL", kin_eval_null, FLAPFE_EINVAL, "kinematics"},
    {"kinematics_angles: NULL", kin_angles_null, FLAPFE_EINVAL, "out"},
    {"kinematics_check: h", kin_check_h, FLAPFE_EINVAL, "h = -1"},
    {"integrator_create: not assembled", integ_create_bare, FLAPFE_ESTATE, "flapfe_integrator_create"},
    {"integrator_create: scheme", integ_create_scheme, FLAPFE_EINVAL, "scheme"},
    {"set_state: t", integ_set_state_nan, FLAPFE_EINVAL, "flapfe_integrator_set_state"},
    {"step: dt", integ_step_dt, FLAPFE_EINVAL, "dt"},
    {"state: len", integ_state_len, FLAPFE_EINVAL, "len"},
    {"step_stats: NULL", integ_stats_null, FLAPFE_EINVAL, "integrator"},
    {"step_stats: NULL stats", integ_stats_out_null, FLAPFE_EINVAL, "stats"},
    {"step_stats: struct_size", integ_stats_size, FLAPFE_EINVAL, "_INIT"},
    {"advance: t_out in the past", integ_advance_past, FLAPFE_EINVAL, "t_out"},
    {"advance: dt_max", integ_advance_dt, FLAPFE_EINVAL, "dt_max"},
    {"advance: too many steps", integ_advance_many, FLAPFE_ERANGE, "steps"},
    {"advance: stats struct_size", integ_advance_size, FLAPFE_EINVAL, "struct_size"},
    {"root_loads: struct_size", integ_root_size, FLAPFE_EINVAL, "loads->struct_size"},
    {"aero_loads: struct_size", aero_eval_size, FLAPFE_EINVAL, "out->struct_size"},
    {"create: divergence_ratio < 0", integ_divergence_neg, FLAPFE_EINVAL, "divergence_ratio = -1"},
    {"advance_adaptive: rtol 0", integ_adapt_rtol, FLAPFE_EINVAL, "0 < rtol < 1 (got 0)"},
    {"advance_adaptive: atol NaN", integ_adapt_atol, FLAPFE_EINVAL, "finite atol"},
    {"advance_adaptive: dt_min > dt_max", integ_adapt_minmax, FLAPFE_EINVAL, "dt_min = 0.01 above dt_max"},
    {"advance_adaptive: safety 1.5", integ_adapt_safety, FLAPFE_EINVAL, "safety in (0, 1] (got 1.5)"},
    {"advance_adaptive: shrink 1", integ_adapt_shrink, FLAPFE_EINVAL, "shrink in (0, 1) (1)"},
    {"advance_adaptive: ctl struct_size", integ_adapt_size, FLAPFE_EINVAL, "ctl"},
    {"advance_adaptive: t_out in the past", integ_adapt_past, FLAPFE_EINVAL, "t_out = -1"},
    {"advance_adaptive: NULL integrator", integ_adapt_null, FLAPFE_EINVAL, "integrator"},
    {"run_periodic: peaks struct_size", integ_periodic_size, FLAPFE_EINVAL, "peaks->struct_size"},
    {"add_load: fn", integ_add_load_null, FLAPFE_EINVAL, "fn"},
    {"export_effective: part", integ_effective_part, FLAPFE_EINVAL, "part"},
    {"root_loads: ref", integ_root_ref, FLAPFE_EINVAL, "ref"},
    {"integrator_write_vtk: path", integ_vtk_path, FLAPFE_EIO, "cannot open"},
    {"rigid_state: NULL", integ_rigid_null, FLAPFE_EINVAL, "'s'"},
    {"aero_loads: no aero", integ_aero_none, FLAPFE_ESTATE, "no aerodynamic"},
    {"run_periodic: period", integ_periodic_period, FLAPFE_EINVAL, "period"},
    {"run_periodic: NaN ref", integ_periodic_ref_nan, FLAPFE_EINVAL, "ref is not finite"},
    {"run_periodic: step_rtol < 0", integ_periodic_rtol, FLAPFE_EINVAL, "0 <= step_rtol < 1 (got -0.001)"},
    {"loads_to_inertial: NULL", loads_inertial_null, FLAPFE_EINVAL, "'s'"},
    {"rayleigh: f1 = f2", rayleigh_same_f, FLAPFE_EINVAL, "f1 != f2"},
    {"history_create: probe", history_create_probe, FLAPFE_ERANGE, "no element"},
    {"history_record: NULL", history_record_null, FLAPFE_EINVAL, "history"},
    {"write_pvd: NULL", pvd_null, FLAPFE_EINVAL, "path"},
    {"write_pvd: path", pvd_path, FLAPFE_EIO, "cannot open"},
    {"aero_create_pressure: fn", aero_pressure_fn, FLAPFE_EINVAL, "'fn'"},
    {"quasi_steady: rho", aero_qs_rho, FLAPFE_EINVAL, "air density"},
    {"quasi_steady: U = 0", aero_qs_zero, FLAPFE_EINVAL, "blade-element"},
    {"blade_element: fit", aero_be_fit, FLAPFE_EINVAL, "fit"},
    {"blade_element: terms", aero_be_terms, FLAPFE_EINVAL, "terms"},
    {"blade_element: edges", aero_be_edges, FLAPFE_EINVAL, "ascending"},
    {"blade_element: rotational_cop", aero_be_rot_cop, FLAPFE_EINVAL, "rotational_cop"},
    {"blade_element: up", aero_be_up_zero, FLAPFE_EINVAL, "up direction"},
    {"blade_element: forward", aero_be_forward_nan, FLAPFE_EINVAL, "not finite"},
    {"blade_element: wagner", aero_be_wagner, FLAPFE_EINVAL, "wagner"},
    {"thin_aerofoil: opts", aero_ta_null, FLAPFE_EINVAL, "opts"},
    {"thin_aerofoil: U = 0", aero_ta_zero, FLAPFE_EINVAL, "zero"},
    {"thin_aerofoil: wagner", aero_ta_wagner, FLAPFE_EINVAL, "wagner"},
    {"thin_aerofoil: semichord", aero_ta_semichord, FLAPFE_EINVAL, "semichord"},
    {"thin_aerofoil: struct_size", aero_ta_size, FLAPFE_EINVAL, "struct_size"},
    {"thin_aerofoil: up", aero_ta_up, FLAPFE_EINVAL, "up direction"},
    {"integrator: lag len", integ_lag_len, FLAPFE_EINVAL, "lag states"},
    {"integrator: lag NULL", integ_lag_get_null, FLAPFE_EINVAL, "integrator"},
    {"pressure: fn", aero_pressure_null, FLAPFE_EINVAL, "fn"},
    {"aero_evaluate: NULL", aero_eval_null, FLAPFE_EINVAL, "aero"},
    {"fit_coefficients: host", aero_fit_host, FLAPFE_EINVAL, "fit"},
    {"wing_parse: NULL", wing_parse_null, FLAPFE_EINVAL, "text"},
    {"wing_read: missing", wing_read_missing, FLAPFE_EIO, "cannot open"},
};

static void catalogue(void **state) {
  (void)state;
  F.mat = NULL, F.mesh = NULL, F.kin = NULL, F.aero = NULL, F.integ = NULL;
  flapfe_material *mat = NULL;
  assert_ok(flapfe_material_create_isotropic(70e9, 0.3, 3000, &mat));
  flapfe_mesh *mesh = test_plate(1, 0.5, 4, 2, 1e-3, 70e9, 0.3, 3000, 1);
  F.model = test_model(mesh);
  assert_ok(flapfe_model_create(mesh, NULL, &F.bare));
  F.modal = test_modes(F.model, 2, FLAPFE_EIG_LAPACK_BAND);
  flapfe_kinematics *kin = NULL;
  assert_ok(flapfe_kinematics_create_flap_pitch(ok_cb, NULL, NULL, &kin));
  flapfe_integrator *integ = NULL;
  assert_ok(flapfe_integrator_create(F.model, NULL, NULL, NULL, &integ));
  F.n = flapfe_model_dof_count(F.model);
  F.v = calloc(100000, sizeof(double));
  NANV = calloc(100000, sizeof(double));
  NANV[7] = NAN;
  memset(&S0, 0, sizeof S0);
  for (size_t k = 0; k < sizeof cases / sizeof cases[0]; ++k) {
    /* each case sees the live handles; its outputs are checked untouched */
    F.mat = mat, F.mesh = mesh, F.kin = kin, F.integ = integ, F.aero = NULL;
    DMAT = (flapfe_material *)(void *)&F, DME = (flapfe_mesh *)(void *)&F; /* poisoned */
    DM = (flapfe_model *)(void *)&F, DMD = (flapfe_modal *)(void *)&F;
    DK = (flapfe_kinematics *)(void *)&F, DI = (flapfe_integrator *)(void *)&F;
    DA = (flapfe_aero *)(void *)&F;
    const int st = cases[k].call();
    if (st != cases[k].status)
      fail_msg("%s: status %d, expected %d (%s)", cases[k].name, st, cases[k].status,
               flapfe_last_error());
    if (!strstr(flapfe_last_error(), cases[k].word))
      fail_msg("%s: detail '%s' does not mention '%s'", cases[k].name, flapfe_last_error(),
               cases[k].word);
    const void *poison = &F;
    const void *outs[7] = {DMAT, DME, DM, DMD, DK, DI, DA};
    for (int o = 0; o < 7; ++o)
      if (outs[o] && outs[o] != poison)
        fail_msg("%s: a failed create left its output set", cases[k].name);
  }
  print_message("%zu bad calls, each refused with its status and detail\n",
                sizeof cases / sizeof cases[0]);
  (void)ok_load;
  free(F.v), free(NANV);
  flapfe_integrator_free(integ);
  flapfe_kinematics_free(kin);
  flapfe_modal_free(F.modal);
  flapfe_model_free(F.bare);
  flapfe_model_free(F.model);
  flapfe_mesh_free(mesh);
  flapfe_material_free(mat);
}

int main(void) {
  const struct CMUnitTest tests[] = {cmocka_unit_test(catalogue)};
  return cmocka_run_group_tests_name("catalogue", tests, NULL, NULL);
}
