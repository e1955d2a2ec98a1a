/**
 * @file
 * flapfe/vtk.h - output for ParaView: legacy-VTK meshes with DOF fields, and
 * .pvd collections of them for animations.
 */
#ifndef FLAPFE_VTK_H
#define FLAPFE_VTK_H

#include <stddef.h>

#include "flapfe/export.h"
#include "flapfe/integrator.h"
#include "flapfe/model.h"

#ifdef __cplusplus
extern "C" {
#endif

/**
 * Writes a legacy-VTK unstructured grid (ParaView) of the mesh with one
 * point vector field (u, v, w) per DOF vector fields[k] (length n), named
 * names[k] (no spaces), and each element's section index as the cell scalar
 * "section" (the material map of a multi-material wing). n_fields may be 0
 * (mesh only).
 */
FLAPFE_API int flapfe_model_write_vtk(const flapfe_model *model, size_t n_fields,
                                      const char *const *names, const double *const *fields,
                                      const char *path);

/** Writes the integrator's current deformed wing (q, v) to a legacy-VTK file;
 * with an aero model also "aero_pressure" (its z component: the pressure
 * [Pa] lumped at the nodes). */
FLAPFE_API int flapfe_integrator_write_vtk(const flapfe_integrator *integ,
                                           const char *path);

/** Writes a ParaView collection (.pvd) of n VTK files with their times [s]. */
FLAPFE_API int flapfe_write_pvd(size_t n, const double *times, const char *const *files,
                                const char *path);

#ifdef __cplusplus
}
#endif

#endif /* FLAPFE_VTK_H */
