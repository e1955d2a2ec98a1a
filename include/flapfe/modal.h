/**
 * @file
 * flapfe/modal.h - natural frequencies and mode shapes.
 *
 * Solves K phi = lambda M phi for the lowest modes of an assembled model,
 * lambda = omega^2 [rad^2/s^2], f = omega / (2 pi) [Hz], phi mass-normalised
 * (phi^T M phi = 1) over all DOFs, zero on clamped DOFs.
 *
 * Clamped DOFs are eliminated exactly in the eigen-solve (the limit of an
 * infinite penalty), so the frequencies do not depend on the penalty factor.
 * An unclamped mesh is allowed: its six rigid-body modes come out with
 * (near-)zero frequencies.
 *
 * Methods (no hand-written eigensolver; LAPACK and ARPACK-ng do the work):
 *  - FLAPFE_EIG_LAPACK_BAND: LAPACK dsbgvx on the band matrices. Always
 *    available; needs an n x n workspace, so it suits up to a few thousand DOF.
 *  - FLAPFE_EIG_ARPACK: shift-invert Lanczos (ARPACK-ng dsaupd/dseupd, mode 3)
 *    with a Cholesky factorisation of K - sigma M: sparse (SuiteSparse
 *    CHOLMOD, its fill-reducing ordering; optional at build time,
 *    flapfe_modal_cholmod_available()) or banded (LAPACK dpbtrf, always
 *    there), chosen by the `factor` option. Scales to 10^5 DOF.
 *    Optional at build time (flapfe_modal_arpack_available()). ARPACK keeps
 *    internal static state, so libflapfe serialises its ARPACK calls with an
 *    internal lock: concurrent solves in distinct threads are safe but do not
 *    run in parallel.
 *  - FLAPFE_EIG_LAPACK_DENSE: LAPACK dsygvx on dense copies (reference and
 *    benchmarking; n^2 memory).
 *  - FLAPFE_EIG_AUTO: ARPACK when available and the problem is not tiny,
 *    else the band path.
 */
#ifndef FLAPFE_MODAL_H
#define FLAPFE_MODAL_H

#include <stddef.h>

#include "flapfe/export.h"
#include "flapfe/model.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Opaque modal solver with its workspace and results. */
typedef struct flapfe_modal flapfe_modal;

/** Eigen-solver choice. */
/**
 * The factorisation of K - sigma M behind the ARPACK path.
 *
 * Out of memory: the band factor and the library's own allocations fail with
 * FLAPFE_ENOMEM and change nothing. CHOLMOD's supernodal kernels run under
 * OpenMP, and an allocation failure inside libgomp (Debian's SuiteSparse is
 * built with it) prints and exits the host process, which no library can
 * catch. A host that must survive memory exhaustion (a service, a long
 * optimisation) should ask for FLAPFE_FACTOR_BAND, or link a SuiteSparse
 * built without OpenMP. AUTO picks CHOLMOD where the banded factor's work
 * n kd^2 of the factorised system reaches 3e10 (about the whole 200 x 100
 * plate: n = 121 806, kd = 617), except when the host has set its own
 * allocator (flapfe_set_allocator): a host that manages the memory gets the
 * band factor, whose allocations reach it.
 *
 * The factorised system: a plate at rest whose sections lie on their
 * mid-planes has no stiffness or mass coupling its in-plane DOFs (u, v) with
 * its bending DOFs, and the ARPACK path then solves the two blocks apart
 * (the bending block by shift-invert, the in-plane block only where one of
 * its eigenvalues lies below the k-th bending one, which one factorisation
 * proves or refutes): each block's n and kd are the factorised system's.
 * Results are the whole pencil's; the split is checked entry by entry and
 * left out wherever the operator couples the blocks (an offset section, a
 * deflected von Karman plate, a rotation that couples them).
 */
typedef enum flapfe_factor {
  FLAPFE_FACTOR_AUTO = 0,    /**< CHOLMOD when built in, n kd^2 >= 3e10 and no host
                                  allocator set; else the band */
  FLAPFE_FACTOR_BAND = 1,    /**< LAPACK banded Cholesky (n x (kd + 1) doubles) */
  FLAPFE_FACTOR_CHOLMOD = 2  /**< SuiteSparse CHOLMOD sparse Cholesky */
} flapfe_factor;

/** The eigen-solver. */
typedef enum flapfe_eig_method {
  FLAPFE_EIG_AUTO = 0,        /**< chosen by size (the default) */
  FLAPFE_EIG_LAPACK_BAND = 1, /**< LAPACK banded generalized eigen-solver */
  FLAPFE_EIG_ARPACK = 2,      /**< ARPACK shift-invert Lanczos (needs ARPACK-ng) */
  FLAPFE_EIG_LAPACK_DENSE = 3 /**< LAPACK dense (small models, a reference) */
} flapfe_eig_method;

/** Modal options. Initialise with FLAPFE_MODAL_OPTIONS_INIT or _init(). */
typedef struct flapfe_modal_options {
  size_t struct_size; /**< sizeof(flapfe_modal_options) */
  size_t n_modes;     /**< number of lowest modes wanted, >= 1 (10) */
  int method;         /**< a flapfe_eig_method (FLAPFE_EIG_AUTO) */
  int use_shift;      /**< nonzero: use `shift` as sigma for ARPACK (0) */
  double shift;       /**< sigma [rad^2/s^2] below the lowest wanted lambda */
  double tol;         /**< ARPACK relative residual tolerance (1e-12; the
                           eigenvalue error is quadratic in it, so lambda is
                           then good to ~1e-15; 0 = machine precision, slower) */
  size_t max_iter;    /**< ARPACK restarts limit (300) */
  int factor;         /**< a flapfe_factor for the ARPACK path (FLAPFE_FACTOR_AUTO) */
} flapfe_modal_options;

/** flapfe_modal_options with its defaults (the values in its fields' comments). */
#define FLAPFE_MODAL_OPTIONS_INIT \
  {sizeof(flapfe_modal_options), 10u, FLAPFE_EIG_AUTO, 0, 0.0, 1e-12, 300u, FLAPFE_FACTOR_AUTO}

/**
 * Writes the defaults into the first min(size, sizeof *opts) bytes of *opts
 * and sets struct_size to that (pass sizeof the host's struct).
 */
FLAPFE_API void flapfe_modal_options_init(flapfe_modal_options *opts, size_t size);

/** 1 if this build has the ARPACK path, else 0. */
FLAPFE_API int flapfe_modal_arpack_available(void);

/** 1 if this build has the CHOLMOD factor (FLAPFE_FACTOR_CHOLMOD), else 0. */
FLAPFE_API int flapfe_modal_cholmod_available(void);

/** The factor the last solve of the ARPACK path used (a flapfe_factor: BAND
 * or CHOLMOD), 0 before any such solve. */
FLAPFE_API int flapfe_modal_factor_used(const flapfe_modal *modal);

/**
 * Creates a modal solver for `model` and allocates its workspace. The model
 * is borrowed: it must outlive the solver. opts may be NULL for defaults.
 * n_modes larger than the number of free DOFs is refused (FLAPFE_EINVAL).
 */
FLAPFE_API int flapfe_modal_create(const flapfe_model *model,
                                   const flapfe_modal_options *opts,
                                   flapfe_modal **out);

/** Frees a solver; NULL is accepted. */
FLAPFE_API void flapfe_modal_free(flapfe_modal *modal);

/**
 * Solves for the lowest modes of the model's assembled M and K
 * (FLAPFE_ESTATE if the model is not assembled). Results replace earlier
 * ones; on failure the solver holds no results.
 */
FLAPFE_API int flapfe_modal_solve(flapfe_modal *modal);

/**
 * Solves (K + K_G + K_ww) phi = lambda M phi: the modes of the wing rotating
 * in the model's current state (flapfe_model_setup_rotation, then
 * flapfe_model_set_state with a steady omega). Gyroscopic coupling is left
 * out here (see flapfe_modal_gyroscopic). lambda may be negative when the
 * rotation softens a mode beyond zero frequency (divergence, e.g. without
 * stiffening); its frequency is then reported as 0. Without a user shift,
 * the ARPACK path starts from sigma = -(scale + |omega|^2) and lowers it
 * until K + K_G + K_ww - sigma M factorises.
 */
FLAPFE_API int flapfe_modal_solve_rotating(flapfe_modal *modal);

/**
 * The same for the rigid state s given here: the solver combines the
 * rotating-frame operators of s in its own storage (allocated at its first
 * call), so the model is only read (its own state, set by
 * flapfe_model_set_state, is neither used nor changed). A refused s (not
 * finite, too large) keeps the held modes.
 */
FLAPFE_API int flapfe_modal_solve_rotating_at(flapfe_modal *modal, const flapfe_rigid_state *s);

/**
 * Modes about an operating point: the lowest solutions of K_t(q) phi = lambda
 * M phi, K_t the tangent stiffness of the model's geometry at the deflected
 * state q (len >= dof count): for FLAPFE_GEOMETRY_VON_KARMAN the material
 * and the geometric stiffness of its membrane forces (a wing deflected by a
 * static load, e.g. from flapfe_static_solve, stiffens); for a linear model
 * K itself, whatever q. With s (may be NULL: at rest; needs
 * flapfe_model_setup_rotation) the wing also spins: the rotating frame's
 * stiffness at s is added as in flapfe_modal_solve_rotating_at (spin
 * softening, Euler, and for the linear options their K_G); q is then the
 * spinning equilibrium, whose in-plane field carries a von Karman model's
 * centrifugal stiffening (a Campbell diagram with the non-linear prestress:
 * one equilibrium and one solve per speed). Gyroscopic coupling is left out.
 * The held modes are marked rotating when s is given. A refused call keeps
 * the held modes; a failing solve leaves none. Refused (FLAPFE_EINVAL): a q
 * that deflects by more than the span (flapfe_deflection_measures.
 * deflection_ratio > 1; the integrator's divergence bound), beyond any
 * plate model. A negative eigenvalue (flapfe_modal_eigenvalue) says the
 * operating point is unstable under its load (a panel compressed past
 * buckling); its flapfe_modal_frequency is 0.
 */
FLAPFE_API int flapfe_modal_solve_tangent(flapfe_modal *modal, const double *q, size_t len,
                                          const flapfe_rigid_state *s);

/**
 * Gyroscopic frequencies of the last rotating solve, for a Campbell diagram:
 * the quadratic problem (K + K_G + K_ww + s G + s^2 M) phi = 0 reduced to the
 * held modes (phi_i, i < count), solved in state-space form by LAPACK dgeev.
 * Writes the count frequencies |Im s| / (2 pi) [Hz], ascending, to hz and
 * the largest |Re s| / |s| found (0 for a conservative, stable system) to
 * *max_real (may be NULL). The reduction is exact in the limit of many modes;
 * request more modes than you report for accuracy.
 */
FLAPFE_API int flapfe_modal_gyroscopic(flapfe_modal *modal, double *hz, size_t len,
                                       double *max_real);

/**
 * Modal assurance criterion between held mode i and a reference shape
 * (length >= dof count): (r^T M phi_i)^2 / ((r^T M r)(phi_i^T M phi_i)).
 */
FLAPFE_API int flapfe_modal_mac(const flapfe_modal *modal, size_t i, const double *ref,
                                size_t len, double *mac);

/**
 * Sweep of rotating modes over n_speeds steady rates omega[k] [rad/s] about
 * the body axis `axis` through the root, with the model's stiffening method.
 * Modes are tracked from one speed to the next by the MAC (greedy matching
 * of the highest values), so freq_hz[k * count + j] (count = the solver's
 * n_modes) follows, at speed k, the mode that was mode j at the first speed.
 * Solves at each speed with flapfe_modal_solve_rotating_at: the model is only
 * read (0.3 changed its state); allocates a shape buffer for the sweep.
 */
FLAPFE_API int flapfe_modal_sweep(flapfe_modal *modal, flapfe_model *model,
                                  const double axis[3], const double *omega,
                                  size_t n_speeds, double *freq_hz);

/** Number of modes held after a successful solve (0 otherwise). */
FLAPFE_API size_t flapfe_modal_count(const flapfe_modal *modal);

/** Method actually used by the last solve (a flapfe_eig_method). */
FLAPFE_API int flapfe_modal_method_used(const flapfe_modal *modal);

/**
 * Number of solves with the factorised K - sigma M made by the last ARPACK
 * solve (the main cost beyond one factorisation); 0 for the LAPACK paths.
 */
FLAPFE_API size_t flapfe_modal_solve_count(const flapfe_modal *modal);

/** Eigenvalue lambda_i = omega_i^2 [rad^2/s^2], ascending in i. */
FLAPFE_API int flapfe_modal_eigenvalue(const flapfe_modal *modal, size_t i,
                                       double *lambda);

/** Frequency f_i = sqrt(max(lambda_i, 0)) / (2 pi) [Hz]. */
FLAPFE_API int flapfe_modal_frequency(const flapfe_modal *modal, size_t i,
                                      double *hz);

/** Mass-normalised shape of mode i into phi[0 .. len-1], len >= dof count. */
FLAPFE_API int flapfe_modal_shape(const flapfe_modal *modal, size_t i,
                                  double *phi, size_t len);

/**
 * Modal coordinates of a DOF vector q (length >= dof count): eta_i =
 * phi_i^T M q for i < k (k <= count), written to eta[0 .. k-1].
 */
FLAPFE_API int flapfe_modal_project(const flapfe_modal *modal, const double *q, size_t len,
                                    double *eta, size_t k);

/**
 * Modal effective mass of mode i in the six rigid directions about ref (NULL:
 * the body origin): out[d] = (phi_i^T M r_d)^2 for the mass-normalised mode,
 * r_d the unit translations along x, y, z [kg] and the unit rotations about
 * x, y, z through ref [kg m^2]. Summed over all modes of a free structure it
 * gives the total mass and the inertia; for a clamped wing it says how much of
 * the wing's mass each mode carries to its root.
 */
FLAPFE_API int flapfe_modal_effective_mass(const flapfe_modal *modal, size_t i,
                                           const double ref[3], double out[6]);

/** Character of a mode, for reports. */
typedef enum flapfe_mode_kind {
  FLAPFE_MODE_RIGID = 0,             /**< zero-frequency rigid-body motion */
  FLAPFE_MODE_SPANWISE_BENDING = 1,  /**< w uniform across each chord */
  FLAPFE_MODE_TORSION = 2,           /**< w linear across each chord */
  FLAPFE_MODE_CHORDWISE_BENDING = 3, /**< w curved across the chord */
  FLAPFE_MODE_IN_PLANE = 4,          /**< mostly u, v motion */
  FLAPFE_MODE_PANEL = 5              /**< a local membrane ("drum") mode: the frame
                                          stays still while a flexible panel moves */
} flapfe_mode_kind;

/**
 * Character of mode i: in-plane if most of its kinetic energy is in u, v;
 * panel if the wing has sections of different bending stiffness and the
 * frame (the elements whose D_11 is within a factor 2 of the stiffest) carries
 * less than 0.15 times its share of the mass in the mode's normal kinetic energy
 * (so the membrane moves on a still frame); otherwise w is fitted, chord by
 * chord (nodes sharing an x coordinate), by a + b y, and the largest of the
 * uniform, linear and remaining parts of the mass-weighted w decides. *order (may be NULL) is 1 for the first mode of
 * its kind among modes 0..i, 2 for the second, and so on.
 */
FLAPFE_API int flapfe_modal_kind(const flapfe_modal *modal, size_t i,
                                 flapfe_mode_kind *kind, size_t *order);

/** Static English name of a kind, e.g. "spanwise bending". */
FLAPFE_API const char *flapfe_mode_kind_name(flapfe_mode_kind kind);

/**
 * Writes all held modes to a legacy-VTK file for ParaView: the mesh and one
 * point vector field mode_<k>_<f>Hz of (u, v, w) per mode.
 */
FLAPFE_API int flapfe_modal_write_vtk(const flapfe_modal *modal,
                                      const char *path);

#ifdef __cplusplus
}
#endif

#endif /* FLAPFE_MODAL_H */
