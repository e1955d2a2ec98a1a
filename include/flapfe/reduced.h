/**
 * @file
 * flapfe/reduced.h - the reduced-order integrator: the same host-driven
 * integrator (flapfe/integrator.h: step, state, root loads, run_periodic,
 * the recorder) on a small basis, for design loops.
 *
 * Basis (doc/theory.md, section 11): the `modes` lowest modes of the wing at
 * rest (K + P, M), plus static-correction shapes: (K + P)^-1 f for the load
 * patterns the motion and the air put on the wing - the nine rigid-motion
 * inertia vectors of F_in, and for the blade-element model the strip loads
 * (unit force, pitching and rolling moment of every strip) and the added
 * mass's rigid-motion loads - with their modal part removed, compressed to
 * the directions whose strain-energy share exceeds correction_tol, and the
 * whole basis re-orthogonalised (mass-orthonormal, stiffness-diagonal in the
 * basis). The static corrections make the quasi-static part of the response
 * to every such load exact, so the root loads stay accurate with few modes.
 *
 * Every matrix of the equations (mass with added mass, damping, stiffness
 * with penalty, the fifteen rotating-frame bases, the aerodynamic matrices),
 * the inertial load vectors and the strip reads and loads are projected once
 * at creation; a step is then O(15 r^2 + r^3/3) (the combination and an
 * r x r LU) plus the aerodynamic evaluation, O(strips x r) a pass. The rigid-body modes are
 * projected too, so the root loads of a state cost O(r). Host loads
 * (flapfe_integrator_add_load) and host pressure laws are evaluated on the
 * expanded state and projected, O(n r) a pass.
 *
 * Geometry: the basis and every projection are linear in the deformation, so
 * a von Karman model (flapfe_model_options.geometry) is refused with
 * FLAPFE_EINVAL; it needs the full-order integrator (no modal-derivative or
 * stiffness-coefficient reduction is built).
 *
 * Root loads: a truncated basis gets the penalty reactions P V x only as the
 * mode-displacement estimate (on the insect wing 8 modes and 24 corrections
 * left the root shear 6 % off), while the force summation converges with the
 * modes; so a reduced integrator's flapfe_root_loads.total IS its summed
 * loads (inertia + deformation + air + host), and everything that reads
 * total (run_periodic, the recorder) sees those.
 *
 * Error control: every residual_every steps the full-order residual of the
 * reduced solution, r = F - (M + Ma) q'' - (C + G + Ca) q' - (K + P + K_rot
 * + Ka) q at the step's balance point, is turned into the displacement it
 * leaves unresolved, e = (K + P)^-1 r, and reported in the energy norm
 * relative to the largest deformation seen, eta = |e|_K / max |q|_K. When
 * eta exceeds residual_warn the report says so (the step still succeeds:
 * the host decides).
 *
 * Functions of flapfe/integrator.h that need the full-order matrices of a
 * step (flapfe_integrator_export_effective) refuse a reduced integrator
 * with FLAPFE_ESTATE. The state queries expand q = V x (O(n r)).
 */
#ifndef FLAPFE_REDUCED_H
#define FLAPFE_REDUCED_H

#include <stddef.h>

#include "flapfe/export.h"
#include "flapfe/integrator.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Which static corrections to add (flags). */
enum {
  FLAPFE_CORRECT_INERTIAL = 1, /**< the nine rigid-motion inertia load vectors */
  FLAPFE_CORRECT_AERO = 2      /**< the aerodynamic model's load patterns */
};

/** Reduced-basis options. Initialise with FLAPFE_REDUCED_OPTIONS_INIT. */
typedef struct flapfe_reduced_options {
  size_t struct_size;     /**< sizeof(flapfe_reduced_options) */
  size_t modes;           /**< modes of the wing at rest, >= 1 (8) */
  unsigned corrections;   /**< FLAPFE_CORRECT_* flags (both) */
  double correction_tol;  /**< keep correction directions whose singular value
                               exceeds this fraction of the largest (1e-3) */
  size_t max_corrections; /**< at most this many correction shapes (8) */
  size_t residual_every;  /**< steps between residual samples, 0: never (2000;
                               a sample costs about a hundred reduced steps) */
  double residual_warn;   /**< eta above which the report warns (0.02) */
  double load_tol;        /**< change of the state-dependent loads, relative to the
                               largest of the run so far (since 0.7.2; before: to the
                               step's own), that ends a step's passes (1e-3; replaces
                               the integrator options' load_tol: on the insect wing
                               1e-3 and 1e-4 give the same peak root loads to 0.01 %,
                               and 1e-10 only adds passes). A step may take its second
                               pass without evaluating the loads again when the
                               contraction seen by its last checked steps says that
                               evaluation would change them by less than this
                               (doc/theory.md, section 11, "One evaluation a step"):
                               flapfe_step_stats then shows one evaluation fewer
                               than solves */
  /* since 0.6 */
  double step_warn;       /**< the time step's local error estimate, relative, above
                               which the report warns (1e-3; see
                               flapfe_integrator_reduced_step_error) */
} flapfe_reduced_options;

/** flapfe_reduced_options with its defaults (the values in its fields' comments). */
#define FLAPFE_REDUCED_OPTIONS_INIT                                                   \
  {sizeof(flapfe_reduced_options), 8u, FLAPFE_CORRECT_INERTIAL | FLAPFE_CORRECT_AERO, \
   1e-3, 8u, 2000u, 0.02, 1e-3, 1e-3}

/** Writes the defaults into the first min(size, sizeof *opts) bytes. */
FLAPFE_API void flapfe_reduced_options_init(flapfe_reduced_options *opts, size_t size);

/**
 * Creates a reduced-order integrator: arguments as flapfe_integrator_create,
 * plus the basis options (NULL: defaults). Builds the basis (an eigen-solve
 * and one factorisation of K + P) and every projection. The aerodynamic model
 * may be blade-element, quasi-steady or a host pressure law (the last
 * evaluated on the expanded state). The integrator options' linear-solve
 * fields (linear_solve, tol, max_iter) do not apply: the reduced system is
 * solved directly.
 */
FLAPFE_API int flapfe_integrator_create_reduced(const flapfe_model *model,
                                                const flapfe_kinematics *kin,
                                                const flapfe_aero *aero,
                                                const flapfe_integrator_options *opts,
                                                const flapfe_reduced_options *ropts,
                                                flapfe_integrator **out);

/** 1 if the integrator is reduced-order, 0 if full-order. */
FLAPFE_API int flapfe_integrator_is_reduced(const flapfe_integrator *integ);

/** What the reduced basis holds and what the error control has seen. */
typedef struct flapfe_reduced_report {
  size_t size;          /**< basis size r = modes + corrections */
  size_t modes;         /**< modes at rest in it */
  size_t corrections;   /**< static-correction shapes kept */
  double max_hz;        /**< highest frequency of the basis (its stiffest
                             shape, in the reduced pair) [Hz] */
  size_t samples;       /**< residual samples taken */
  double last_eta;      /**< eta of the last sample (0 before any) */
  double max_eta;       /**< largest eta seen */
  double max_eta_time;  /**< when [s] */
  int warning;          /**< 1 once some eta exceeded residual_warn, or (since 0.6)
                             a step's time-step error exceeded step_warn */
} flapfe_reduced_report;

/** The report of a reduced integrator (FLAPFE_ESTATE for a full-order one). */
FLAPFE_API int flapfe_integrator_reduced_report(const flapfe_integrator *integ,
                                                flapfe_reduced_report *report);

/**
 * Samples the error control now (at the last step's balance point, or at the
 * current state before any step): eta (may be NULL) and the full-order
 * residual itself into res (may be NULL; len >= dof count). Counts as a
 * sample. The residual is orthogonal to the basis up to the load iteration's
 * tolerance (the Galerkin condition): what it holds is what the basis misses.
 */
FLAPFE_API int flapfe_integrator_reduced_residual(flapfe_integrator *integ, double *eta,
                                                  double *res, size_t len);

/**
 * The time step's share of the error, which eta (the reduction's) does not
 * see: each step's local error estimate (Zienkiewicz & Xie, through the
 * step's factor as in flapfe_step_stats.error_estimate) in the mass norm,
 * over the largest state's mass norm since creation. last (may be NULL): the
 * last step's; max, max_time (may be NULL): the largest since creation and
 * when [s]. Above step_warn the report's warning is set: the steps are too
 * long for the response (run_periodic's step_rtol or
 * flapfe_integrator_advance_adaptive choose them). Measured on the main job
 * (to its periodic cycle at 50 steps per cycle; peak root loads against
 * 1600 steps): max 3.8e-3 at 3 Hz, 3.5e-3 at 4 Hz, 1.4e-3 at 7 Hz with the
 * peaks 2 %, 4.4 %, 1.6 % low; 4.2e-4 at 11.6 Hz with 0.1 %; at 400 steps
 * 9e-6 (4 Hz): so the default step_warn = 1e-3 flags the runs whose peaks
 * are off by more than about 1 %. FLAPFE_ESTATE for a
 * full-order integrator (its flapfe_step_stats.error_estimate is the same
 * figure in metres).
 */
FLAPFE_API int flapfe_integrator_reduced_step_error(const flapfe_integrator *integ,
                                                    double *last, double *max,
                                                    double *max_time);

/** Copies basis shape j (0 <= j < size; mass-orthonormal, with added mass) into
 * v (len >= dof count): q = sum_j x_j v_j. */
FLAPFE_API int flapfe_integrator_reduced_basis(const flapfe_integrator *integ, size_t j,
                                               double *v, size_t len);

#ifdef __cplusplus
}
#endif

#endif /* FLAPFE_REDUCED_H */
