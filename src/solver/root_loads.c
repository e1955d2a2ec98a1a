/*
 * Loads on the wing root (doc/theory.md, "Root loads"): the force and moment
 * the wing exerts on its clamped nodes, from the penalty reactions P q, and
 * the same from the force summation on the free wing, split into the
 * rigid-body inertia F_in, the part due to the deformation, the aerodynamic
 * and the host's external loads. Resultants are projections on the mesh's
 * six rigid-body modes about a reference point (virtual work), so slope DOFs
 * contribute their moments consistently. Each stepper computes them from
 * its own state (full_order.c, reduced.c); this file holds the public calls.
 */
#include <stddef.h>
#include <stdlib.h>
#include <string.h>

#include "../aero/aero_impl.h"
#include "../core/core.h"
#include "flapfe/aero.h"
#include "integrator_impl.h"

int flapfe_integrator_root_loads(const flapfe_integrator *it, const double ref[3],
                                 flapfe_root_loads *L) {
  static const char fn[] = "flapfe_integrator_root_loads";
  FLAPFE_CHECK_NULL(it, "integrator");
  int st = flapfe__output_check(L, offsetof(flapfe_root_loads, max_slope), fn, "loads");
  if (st) return st;
  double hinge[3] = {0, 0, 0}; /* NULL: the flap hinge (the origin unless mounted) */
  if (!ref && it->kin) {
    if ((st = flapfe_kinematics_hinge_point(it->kin, it->cur.t, hinge))) return st;
  }
  const double *r0 = ref ? ref : hinge;
  if (!flapfe__all_finite(r0, 3)) return flapfe__fail(FLAPFE_EINVAL, "%s: ref not finite", fn);
  flapfe_root_loads out;
  if ((st = it->ops->root_loads(it, r0, &out))) return st;
  /* the state's range of validity */
  const double *q = it->cur.q;
  double *x = NULL; /* a reduced state's expansion (this call is const: its own buffer) */
  if (it->ops->reduced) {
    if (!(x = flapfe__calloc(it->n, sizeof(double))))
      return flapfe__fail(FLAPFE_ENOMEM, "%s: allocation failed", fn);
    it->ops->state(it, x, NULL, NULL);
    q = x;
  }
  flapfe_deflection_measures m;
  flapfe__deflection_measures(it->mo, q, &m);
  flapfe__free(x);
  out.max_slope = m.max_slope, out.deflection_ratio = m.deflection_ratio;
  out.panel_ratio = m.panel_ratio, out.linear_range_exceeded = m.linear_range_exceeded;
  out.model_range_exceeded = m.model_range_exceeded;
  flapfe__output_put(L, &out, sizeof out);
  return FLAPFE_OK;
}

int flapfe_integrator_aero_loads(const flapfe_integrator *it, double *f, size_t len,
                                 double *strips, flapfe_aero_loads *out) {
  static const char fn[] = "flapfe_integrator_aero_loads";
  FLAPFE_CHECK_NULL(it, "integrator");
  const int st0 = flapfe__output_check(out, FLAPFE__AERO_LOADS_V06, fn, "out");
  if (st0) return st0;
  if (!it->aero)
    return flapfe__fail(FLAPFE_ESTATE, "%s: the integrator has no aerodynamic model", fn);
  const flapfe_rigid_state *s = flapfe__integ_rotating(it) ? &it->state : NULL;
  if (!it->ops->reduced) /* with the lag states of its terms, if any */
    return flapfe__aero_evaluate_lagged(it->aero,
                                        flapfe__aero_terms_lag(it->aero, it->terms, it->nterms),
                                        it->cur.t, s, it->cur.q, it->cur.v, it->cur.a, f, len,
                                        strips, out);
  /* a reduced state: its full-length expansion */
  double *q = flapfe__calloc(3 * it->n, sizeof(double));
  if (!q) return flapfe__fail(FLAPFE_ENOMEM, "%s: allocation failed", fn);
  it->ops->state(it, q, q + it->n, q + 2 * it->n);
  const int st = flapfe_aero_evaluate(it->aero, it->cur.t, s, q, q + it->n, q + 2 * it->n, f,
                                      len, strips, out);
  flapfe__free(q);
  return st;
}
