/*
 * mpi_sweep - a design sweep beyond one machine: N flapping frequencies of a
 * 100 mm aluminium plate with blade-element air, distributed over MPI ranks
 * (rank r runs cases r, r + size, ...), each case with its own motion and
 * integrator on the one model and aerodynamic model of its process;
 * rank 0 gathers the peak root loads and prints the table. The same program
 * with --threads T runs the sweep on T threads of one process instead
 * (flapfe_sweep_run), and prints the same table bit for bit.
 *
 *   mpirun -np 2 mpi_sweep [--cases N]
 *   mpi_sweep --threads 2 [--cases N]
 * On a cluster: mpirun --hostfile hosts -np 64 mpi_sweep --cases 256, or
 * under a batch scheduler its launcher (srun -n 64 mpi_sweep --cases 256).
 */
#define _POSIX_C_SOURCE 200809L
#include <mpi.h>

#include "example_util.h"

typedef struct res {
  double f, peak_Fz, peak_My, peak_aero_My;
} res;

/* What every case reads: one assembled model with its rotation set up and
 * one aerodynamic model, built once per process and shared by its threads
 * (integrators only read them). */
typedef struct shared {
  const flapfe_model *mo;
  const flapfe_aero *ae;
} shared;

static int one_case(size_t k, void *result, void *user) {
  const shared *sh = user;
  res *r = result;
  r->f = 6.0 + 1.0 * (double)k;
  const flapfe_harmonic h = {sizeof(flapfe_harmonic), r->f, 0.6, 0.0, 0.0, 0.5, 1.5707963267948966, 0.0};
  flapfe_kinematics *kin = NULL;
  flapfe_integrator *it = NULL;
  int st = flapfe_kinematics_create_harmonic(&h, &kin);
  if (!st) st = flapfe_integrator_create(sh->mo, kin, sh->ae, NULL, &it);
  for (int s = 0; s < 300 && !st; ++s) { /* 1.5 cycles at 200 steps a cycle */
    st = flapfe_integrator_step(it, 1.0 / (200 * r->f));
    flapfe_root_loads L = FLAPFE_ROOT_LOADS_INIT;
    if (!st) st = flapfe_integrator_root_loads(it, NULL, &L);
    if (!st) {
      r->peak_Fz = fmax(r->peak_Fz, fabs(L.total[2]));
      r->peak_My = fmax(r->peak_My, fabs(L.total[4]));
      r->peak_aero_My = fmax(r->peak_aero_My, fabs(L.aero[4]));
    }
  }
  flapfe_integrator_free(it);
  flapfe_kinematics_free(kin);
  return st;
}

static void print_table(const res *r, size_t n) {
  puts("freq_hz,peak_Fz,peak_My,peak_aero_My");
  for (size_t k = 0; k < n; ++k)
    printf("%.17g,%.17g,%.17g,%.17g\n", r[k].f, r[k].peak_Fz, r[k].peak_My, r[k].peak_aero_My);
}

int main(int argc, char **argv) {
  long threads = 0, n = 6;
  if (ex_wants_help(argc, argv)) {
    fputs("usage: mpi_sweep [--threads T] [--cases N]   (under mpirun without --threads)\n"
          "A design sweep of flapping cases, over MPI ranks or on threads, bit-identical.\n"
          "  --threads T    run on T threads in one process, 1..64 (0: over the MPI ranks)\n"
          "  --cases N      cases, 1..10000 (6)\n", stdout);
    return 0;
  }
  for (int i = 1; i < argc; ++i) {
    double d;
    if (i + 1 < argc && !strcmp(argv[i], "--threads") && ex_number(argv[i + 1], &d) && d >= 1 &&
        d <= 64 && d == floor(d))
      threads = (long)d, ++i;
    else if (i + 1 < argc && !strcmp(argv[i], "--cases") && ex_number(argv[i + 1], &d) && d >= 1 &&
             d <= 10000 && d == floor(d))
      n = (long)d, ++i;
    else return ex_bad("mpi_sweep", argc, argv, i);
  }
  plate_args a = plate_args_default(10, 4, 1, "");
  a.L = 0.1, a.B = 0.04, a.H = 0.5e-3, a.E = 60e9, a.nu = 0.33, a.rho = 2400;
  double x[11], y[5];
  for (int i = 0; i <= 10; ++i) x[i] = a.L * i / 10;
  for (int j = 0; j <= 4; ++j) y[j] = a.B * j / 4;
  flapfe_material *mat = NULL;
  flapfe_mesh *mesh = NULL;
  int st = flapfe_material_create_isotropic(a.E, a.nu, a.rho, &mat);
  if (!st) st = flapfe_mesh_create_grid(x, 11, y, 5, NULL, 0, &mesh);
  if (!st) st = flapfe_mesh_set_section(mesh, FLAPFE_ALL_ELEMENTS, mat, a.H, 0.0);
  if (!st) st = flapfe_mesh_clamp_line(mesh, FLAPFE_AXIS_X, 0.0, 1e-12, NULL);
  flapfe_material_free(mat);
  flapfe_model *mo = NULL;
  flapfe_aero *ae = NULL;
  if (!st) st = flapfe_model_create(mesh, NULL, &mo);
  if (!st) st = flapfe_model_assemble(mo);
  if (!st) st = flapfe_model_setup_rotation(mo, FLAPFE_STIFFENING_MEMBRANE);
  if (!st) st = flapfe_aero_create_blade_element(mo, NULL, &ae);
  if (st) {
    fprintf(stderr, "mpi_sweep: %s\n", flapfe_last_error());
    flapfe_aero_free(ae), flapfe_model_free(mo), flapfe_mesh_free(mesh);
    return 1;
  }
  shared sh = {mo, ae};
  res *all = calloc((size_t)n, sizeof *all);
  if (!all) return 1;
  if (threads) { /* one process, T threads: the reference table */
    size_t failed;
    st = flapfe_sweep_run((size_t)n, (size_t)threads, one_case, all, sizeof *all, &sh, &failed);
    if (st) fprintf(stderr, "mpi_sweep: %s\n", flapfe_last_error());
    else print_table(all, (size_t)n);
    free(all);
    flapfe_aero_free(ae), flapfe_model_free(mo), flapfe_mesh_free(mesh);
    return st ? 1 : 0;
  }
  MPI_Init(&argc, &argv);
  int rank, size;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  /* rank r computes cases r, r + size, ...; the others stay zero, and a sum
   * over ranks gathers the table (each entry has exactly one contributor) */
  res *mine = calloc((size_t)n, sizeof *mine);
  int bad = !mine;
  for (long k = rank; k < n && !bad; k += size)
    if (one_case((size_t)k, &mine[k], &sh)) {
      fprintf(stderr, "mpi_sweep: rank %d, case %ld: %s\n", rank, k, flapfe_last_error());
      bad = 1;
    }
  int any_bad = 0;
  MPI_Allreduce(&bad, &any_bad, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
  if (!any_bad)
    MPI_Reduce(mine, all, (int)(4 * n), MPI_DOUBLE, MPI_SUM, 0, MPI_COMM_WORLD);
  if (!any_bad && rank == 0) print_table(all, (size_t)n);
  free(mine), free(all);
  flapfe_aero_free(ae), flapfe_model_free(mo), flapfe_mesh_free(mesh);
  MPI_Finalize();
  return any_bad ? 1 : 0;
}
