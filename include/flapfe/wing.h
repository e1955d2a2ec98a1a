/**
 * @file
 * flapfe/wing.h - wings described as a tensor grid of cells, each absent or
 * of a named material, read from the library's wing grid format; and the mass
 * properties of a meshed wing.
 *
 * Units: SI (m, kg, kg m^2).
 *
 * The wing grid format (text, one token stream; '#' starts a comment line):
 * @verbatim
 *   nx ny                      cell columns along x (span), cell rows along y (chord)
 *   x_0 ... x_nx               nx + 1 strictly increasing x grid lines [m]
 *   y_0 ... y_ny               ny + 1 strictly increasing y grid lines [m]
 *   ny rows of nx characters   row j: the cells between y_j and y_(j+1); column i:
 *                              between x_i and x_(i+1); '.' absent, any other
 *                              printable character a material code
 * Directive lines (comments to other readers) give what the file knows:
 *   #! material <code> <name> E <Pa> nu <-> rho <kg/m^3> t <m>
 *   #! clamp x0                (all DOFs fixed on the root line x = x_0)
 * @endverbatim
 * data/wings/insect_wing.txt is the paper's second test case in this format.
 */
#ifndef FLAPFE_WING_H
#define FLAPFE_WING_H

#include <stddef.h>

#include "flapfe/export.h"
#include "flapfe/material.h"
#include "flapfe/mesh.h"
#include "flapfe/model.h"

#ifdef __cplusplus
extern "C" {
#endif

/** A host binding of a material code: material and thickness for its cells. */
typedef struct flapfe_wing_material {
  char code;                       /**< the cell character, e.g. 'A' */
  const flapfe_material *material; /**< borrowed: copied into the mesh's sections */
  double thickness;                /**< [m], > 0 */
} flapfe_wing_material;

/**
 * Per-element sections from a material map in one call: element e gets the
 * material and thickness bound to codes[e] (n_codes = the element count).
 * Every code is checked before anything is set, so a failure (an unbound
 * code, with its element in the message) leaves the mesh as it was.
 */
FLAPFE_API int flapfe_mesh_set_sections(flapfe_mesh *mesh, const char *codes, size_t n_codes,
                                        const flapfe_wing_material *map, size_t n_map);

/** Longest material name kept from a file. */
#define FLAPFE_WING_NAME_MAX 32

/** What a wing file described, besides the mesh. */
typedef struct flapfe_wing_info {
  size_t nx; /**< cell columns and rows in the file (before refining) */
  size_t ny; /**< cell columns and rows in the file (before refining) */
  size_t cells;              /**< present cells in the file */
  size_t n_codes;            /**< distinct material codes used */
  char codes[16];            /**< the codes, in order of first appearance */
  size_t code_cells[16];     /**< cells of each code (file cells, before refining) */
  char names[16][FLAPFE_WING_NAME_MAX]; /**< their names from the file ("" if none) */
  int clamped;               /**< the file asked for the root clamp */
} flapfe_wing_info;

/**
 * Parses a wing grid from text[0 .. len-1] into a mesh with every cell
 * subdivided refine x refine (refine >= 1). Each code used must be bound,
 * by map (n_map entries; map may be NULL with n_map 0) or else by the file's
 * "#! material" line; host bindings win. Elements get their cell's section;
 * "#! clamp x0" clamps the root line. info (may be NULL) receives what the
 * file described. Errors: FLAPFE_EPARSE with the line in the message,
 * FLAPFE_EINVAL for unbound codes or bad arguments.
 */
FLAPFE_API int flapfe_wing_parse(const char *text, size_t len, unsigned refine,
                                 const flapfe_wing_material *map, size_t n_map,
                                 flapfe_mesh **out, flapfe_wing_info *info);

/** As flapfe_wing_parse, from the file `path` (FLAPFE_EIO if unreadable). */
FLAPFE_API int flapfe_wing_read(const char *path, unsigned refine,
                                const flapfe_wing_material *map, size_t n_map,
                                flapfe_mesh **out, flapfe_wing_info *info);

/** Mass properties of a wing in its body frame. */
typedef struct flapfe_mass_properties {
  double mass;           /**< total mass [kg] */
  double com[3];         /**< centre of mass (z = 0: the mid-plane) [m] */
  double inertia[9];     /**< inertia tensor about the point asked for, body
                              axes, column-major [kg m^2] (thin plate) */
} flapfe_mass_properties;

/**
 * Total mass, centre of mass and the inertia tensor about point ref (NULL:
 * the body origin, the root point on the flap axis) of the undeformed wing of
 * an assembled model, by its quadrature: J = int rho h (|r|^2 I - r r^T) dA,
 * r = X - ref, X = (x, y, 0).
 */
FLAPFE_API int flapfe_model_mass_properties(const flapfe_model *model, const double ref[3],
                                            flapfe_mass_properties *out);

#ifdef __cplusplus
}
#endif

#endif /* FLAPFE_WING_H */
