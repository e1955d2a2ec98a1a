/**
 * @file
 * flapfe/static.h - static equilibrium of the wing, linear or geometrically
 * non-linear (doc/theory.md, "Large deflections" and "The static solver").
 *
 * Solves  f_int(q) + P q = lambda f_ref + g(lambda, q)  for q at lambda = 1,
 * f_int the plate's internal force for the model's geometry
 * (flapfe_model_options.geometry), P the clamp penalty, f_ref a fixed nodal
 * load (pressures and body forces from flapfe_model_uniform_load, nodal or
 * edge forces the host writes into it; directions fixed in the body frame)
 * and g an optional host load. The load factor is raised from lambda0 to 1
 * in equal increments; each is solved by Newton's method on the consistent
 * tangent with a backtracking line search on the residual norm; an increment
 * that fails is halved and retried (max_halvings in all). A LINEAR model
 * converges in one iteration per increment. Load control cannot follow a
 * path on which the load stops rising (a limit point; the post-buckling path
 * of a compressed cantilever, nearly flat): such a solve ends in
 * FLAPFE_ENOCONV at the load factor where the path flattens. A trial state
 * whose forces are not finite counts as a failed iteration, not an error.
 *
 * A solve that does not converge, or whose tangent stops being positive
 * definite (a limit or bifurcation point: the structure is unstable under the
 * load), fails with FLAPFE_ENOCONV and a message naming the load factor it
 * reached; q and *stats are then unchanged.
 *
 * Threads: the model is only read; solves on one model may run concurrently.
 */
#ifndef FLAPFE_STATIC_H
#define FLAPFE_STATIC_H

#include <stddef.h>

#include "flapfe/export.h"
#include "flapfe/model.h"

#ifdef __cplusplus
extern "C" {
#endif

/**
 * A host load for the static solver: fill f[0 .. n-1] (zeroed before the
 * call) with the generalized nodal load [N, N m per DOF] at load factor
 * lambda for the displacement q; return 0, or non-zero to fail the solve
 * (FLAPFE_ECALLBACK; a non-finite f gives FLAPFE_ENONFINITE). Its dependence
 * on q (a follower load) is not in the tangent: such solves converge
 * linearly rather than quadratically.
 */
typedef int (*flapfe_static_load_fn)(double lambda, const double *q, size_t n, double *f,
                                     void *user);

/** Static solver options. Initialise with FLAPFE_STATIC_OPTIONS_INIT or _init(). */
typedef struct flapfe_static_options {
  size_t struct_size;      /**< sizeof(flapfe_static_options) */
  unsigned increments;     /**< equal load increments from lambda0 to 1, >= 1 (10) */
  unsigned max_iterations; /**< Newton iterations per increment, >= 1 (30) */
  unsigned max_halvings;   /**< halvings of the load increment in all, <= 60 (12): the
                                increment is never grown back, so the smallest is 2^-12 of
                                the first; a path that needs smaller ones ends in
                                FLAPFE_ENOCONV (since 0.9; before: in a row) */
  double rtol;             /**< converged when |r| <= rtol |load| (2-norms), in (0, 0.1) (1e-9) */
  double lambda0;          /**< load factor at which the q given is in equilibrium, [0, 1) (0) */
} flapfe_static_options;

/** flapfe_static_options with its defaults (the values in its fields' comments). */
#define FLAPFE_STATIC_OPTIONS_INIT {sizeof(flapfe_static_options), 10u, 30u, 12u, 1e-9, 0.0}

/** Writes the defaults into *opts (see flapfe_model_options_init). */
FLAPFE_API void flapfe_static_options_init(flapfe_static_options *opts, size_t size);

/** What a static solve did. Initialise with FLAPFE_STATIC_STATS_INIT. */
typedef struct flapfe_static_stats {
  size_t struct_size;     /**< the host's sizeof(flapfe_static_stats) */
  unsigned increments;    /**< load increments accepted */
  unsigned halvings;      /**< increments halved after failing */
  unsigned iterations;    /**< Newton iterations (tangent solves) in all */
  unsigned line_search;   /**< halvings of a Newton step by the line search, in all */
  double residual;        /**< |r| / |load| at the solution */
  double energy;          /**< strain energy U(q) of the solution [J] */
} flapfe_static_stats;

/** flapfe_static_stats with its defaults (the values in its fields' comments). */
#define FLAPFE_STATIC_STATS_INIT {sizeof(flapfe_static_stats), 0u, 0u, 0u, 0u, 0.0, 0.0}

/**
 * Solves for the static equilibrium at lambda = 1. model: assembled. f_ref:
 * the fixed load (length n; NULL for none); load, user: a host load (NULL
 * for none); one of the two must be given. q (length n): on entry the state
 * in equilibrium at opts->lambda0 (zeros for the unloaded plate with
 * lambda0 = 0), on success the solution. opts NULL for the defaults; stats
 * may be NULL.
 */
FLAPFE_API int flapfe_static_solve(const flapfe_model *model, const double *f_ref,
                                   flapfe_static_load_fn load, void *user,
                                   const flapfe_static_options *opts, double *q,
                                   flapfe_static_stats *stats);

#ifdef __cplusplus
}
#endif

#endif /* FLAPFE_STATIC_H */
