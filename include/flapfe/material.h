/**
 * @file
 * flapfe/material.h - linear elastic materials and plate sections.
 *
 * Units: SI throughout (Pa, kg/m^3, m).
 *
 * A material is immutable once created and may be shared read-only between
 * threads. Meshes copy what they need from a material when a section is set,
 * so a material may be freed as soon as it has been assigned.
 *
 * Plane-stress stiffness Q (3x3, column-major, Voigt order xx, yy, xy with
 * engineering shear strain):
 *   Q11 = E1/(1 - nu12 nu21), Q22 = E2/(1 - nu12 nu21),
 *   Q12 = nu12 E2/(1 - nu12 nu21), Q66 = G12, nu21 = nu12 E2/E1.
 * Material axis 1 is the mesh x axis (spanwise), axis 2 is y (chordwise).
 */
#ifndef FLAPFE_MATERIAL_H
#define FLAPFE_MATERIAL_H

#include "flapfe/export.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Opaque, immutable material. */
typedef struct flapfe_material flapfe_material;

/**
 * Isotropic material: Young's modulus E > 0 [Pa], Poisson ratio
 * -1 < nu < 0.5, density rho > 0 [kg/m^3]. Shear modulus G = E/(2(1+nu)).
 * (For a measured G that differs from E/(2(1+nu)), use the orthotropic
 * constructor with E1 = E2 = E and nu12 = nu.)
 * On failure *out is NULL and FLAPFE_EMATERIAL (bad value) or
 * FLAPFE_EINVAL (NULL out) is returned; flapfe_last_error() names the value.
 */
FLAPFE_API int flapfe_material_create_isotropic(double E, double nu, double rho,
                                                flapfe_material **out);

/**
 * Orthotropic material with axes along x (1) and y (2): E1, E2, G12 > 0 [Pa],
 * nu12 with nu12^2 E2/E1 < 1 (Q positive definite), rho > 0 [kg/m^3].
 */
FLAPFE_API int flapfe_material_create_orthotropic(double E1, double E2,
                                                  double nu12, double G12,
                                                  double rho,
                                                  flapfe_material **out);

/** Frees a material; NULL is accepted. */
FLAPFE_API void flapfe_material_free(flapfe_material *mat);

/** Plane-stress matrix Q (column-major 3x3) into q[9]. */
FLAPFE_API int flapfe_material_q(const flapfe_material *mat, double q[9]);

/** Density [kg/m^3]. */
FLAPFE_API int flapfe_material_density(const flapfe_material *mat, double *rho);

/**
 * Section of one material layer of thickness h > 0 [m] whose mid-plane lies
 * at z = offset [m] from the plate reference plane z = 0 (offset 0 for an
 * ordinary plate). Writes (column-major 3x3 each, paper Eq. 6)
 *   A = integral Q dz, B = integral z Q dz, D = integral z^2 Q dz,
 * and rho_h, the mass per unit area [kg/m^2]. Any output may be NULL.
 * B is zero unless offset != 0 (membrane-bending coupling).
 */
FLAPFE_API int flapfe_section_abd(const flapfe_material *mat, double h,
                                  double offset, double A[9], double B[9],
                                  double D[9], double *rho_h);

#ifdef __cplusplus
}
#endif

#endif /* FLAPFE_MATERIAL_H */
