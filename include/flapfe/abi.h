/**
 * @file abi.h
 * Layout queries for bindings and bulk accessors.
 *
 * A binding that mirrors the library's structs (the Python package in
 * python/, a Fortran or Julia wrapper) checks its layouts against the
 * library it loaded: flapfe_struct_size gives the size of each public struct
 * as this library was built, so a mismatch fails loudly at load time rather
 * than overrunning a buffer. The bulk accessors fill whole arrays in one call
 * (node coordinates, DOF indices), for array languages.
 */
#ifndef FLAPFE_ABI_H
#define FLAPFE_ABI_H

#include <stddef.h>

#include "flapfe/export.h"
#include "flapfe/mesh.h"
#include "flapfe/model.h"

#ifdef __cplusplus
extern "C" {
#endif

/**
 * sizeof the public struct named `name` (its typedef name, e.g.
 * "flapfe_integrator_options") as this library was built; 0 for a NULL or
 * unknown name. Sets no error.
 */
FLAPFE_API size_t flapfe_struct_size(const char *name);

/**
 * The coordinates of every node, x0, y0, x1, y1, ... into xy (len >= 2 x the
 * node count) [m].
 */
FLAPFE_API int flapfe_mesh_nodes_xy(const flapfe_mesh *mesh, double *xy, size_t len);

/**
 * The global index of DOF `dof` of every node, node by node, into index
 * (len >= the node count), as flapfe_model_dof_index gives them one at a
 * time.
 */
FLAPFE_API int flapfe_model_dof_indices(const flapfe_model *model, flapfe_dof dof, size_t *index,
                                        size_t len);

#ifdef __cplusplus
}
#endif

#endif
