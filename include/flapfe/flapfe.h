/**
 * @file
 * flapfe/flapfe.h - libflapfe, loads on flexible flapping wings.
 *
 * Umbrella header: include this one. libflapfe models a thin wing as a flat
 * Kirchhoff plate meshed with Bogner-Fox-Schmit rectangles, clamped at its
 * root, and computes its modes and loads.
 *
 * Conventions:
 *  - Units are SI and angles radians, everywhere.
 *  - Names are flapfe_\<object\>_\<verb\>; handles are opaque typed structs made
 *    by flapfe_\<object\>_create*(..., &out) (which sets *out = NULL on failure)
 *    and released by flapfe_\<object\>_free() (which accepts NULL).
 *  - Every fallible call returns an int status (flapfe/error.h): FLAPFE_OK or
 *    a negative code, with a detail message from flapfe_last_error().
 *  - Counts are size_t, reals double, dense matrices column-major.
 *
 * Thread-safety promise:
 *  - The library has no mutable global state. The only process-wide object is
 *    an internal lock that serialises calls into ARPACK (which is not
 *    reentrant); it changes no result.
 *  - Distinct handles may be used from distinct threads at the same time.
 *  - Objects that are no longer modified (a material, a mesh after its
 *    sections and clamps are set, an assembled model) may be shared read-only
 *    by any number of threads. Setting a model's kinematic state
 *    (flapfe_model_set_state, or an integrator stepping it) modifies it.
 *  - Solvers and integrators (flapfe_modal, flapfe_integrator) hold scratch
 *    space: one thread at a time per handle, even for their const queries.
 *  - An aerodynamic model (flapfe_aero) is immutable once created and may
 *    serve several integrators of its model; creating one builds the model's
 *    node-pair pattern, so create it before sharing the model.
 *  - flapfe_sweep_run runs independent cases on threads; each case builds its
 *    own handles, so the results do not depend on the thread count.
 *  - Error details are thread-local.
 *  - The library never changes BLAS threading; set OpenBLAS's thread count
 *    in the host if needed.
 */
#ifndef FLAPFE_FLAPFE_H
#define FLAPFE_FLAPFE_H

#include "flapfe/export.h"
#include "flapfe/version.h"
#include "flapfe/error.h"
#include "flapfe/alloc.h"
#include "flapfe/material.h"
#include "flapfe/kinematics.h"
#include "flapfe/mesh.h"
#include "flapfe/model.h"
#include "flapfe/wing.h"
#include "flapfe/planform.h"
#include "flapfe/gmsh.h"
#include "flapfe/modal.h"
#include "flapfe/integrator.h"
#include "flapfe/reduced.h"
#include "flapfe/static.h"
#include "flapfe/aero.h"
#include "flapfe/probe.h"
#include "flapfe/history.h"
#include "flapfe/vtk.h"
#include "flapfe/sweep.h"
#include "flapfe/stability.h"
#include "flapfe/abi.h"

#endif /* FLAPFE_FLAPFE_H */
