/**
 * @file
 * flapfe/probe.h - the displacement field of a DOF vector at any point of the
 * wing, from the BFS shape functions. Units: SI (m).
 */
#ifndef FLAPFE_PROBE_H
#define FLAPFE_PROBE_H

#include "flapfe/export.h"
#include "flapfe/model.h"

#ifdef __cplusplus
extern "C" {
#endif

/**
 * Displacement (u, v, w) [m] at a point (x, y) of the wing for the DOF vector
 * q (use a velocity vector for velocities), from the shape functions.
 * FLAPFE_ERANGE if the point lies on no element.
 */
FLAPFE_API int flapfe_model_probe(const flapfe_model *model, const double *q, double x,
                                  double y, double out[3]);

#ifdef __cplusplus
}
#endif

#endif /* FLAPFE_PROBE_H */
