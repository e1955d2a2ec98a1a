/**
 * @file
 * flapfe/mesh.h - the wing planform: nodes, rectangular elements, sections
 * and clamped nodes.
 *
 * Units: SI (m). The mesh lives in the body (wing) frame: x spanwise from the
 * root, y chordwise, the undeformed plate in the plane z = 0.
 *
 * The Bogner-Fox-Schmit element is exact only on axis-aligned rectangles that
 * meet on whole edges, so a mesh is always such a set of rectangles: built
 * from a tensor grid (with cells optionally left out, for a wing planform) or
 * from explicit nodes and connectivity, which are validated and refused with
 * FLAPFE_EMESH and a message naming the element and the reason otherwise.
 *
 * Element node order is normalised to counter-clockwise starting at the
 * corner with the smallest x and y: (x0,y0), (x1,y0), (x1,y1), (x0,y1).
 *
 * Life cycle: a mesh is mutable while sections and clamps are being set, by
 * one thread at a time. A model (flapfe/model.h) copies the mesh when it is
 * created, so later changes to the mesh do not affect existing models and the
 * mesh may be freed once the model exists. A mesh that is no longer changed
 * may be read from several threads at once.
 */
#ifndef FLAPFE_MESH_H
#define FLAPFE_MESH_H

#include <stddef.h>

#include "flapfe/export.h"
#include "flapfe/material.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Opaque mesh. */
typedef struct flapfe_mesh flapfe_mesh;

/** Coordinate axes, for coordinate-line node sets. */
typedef enum flapfe_axis { FLAPFE_AXIS_X = 0, FLAPFE_AXIS_Y = 1 } flapfe_axis;

/** Pass as an element index to address every element. */
#define FLAPFE_ALL_ELEMENTS ((size_t)-1)

/**
 * Cell predicate for grid meshes: cell (i, j) spans [x0, x1] x [y0, y1].
 * Return 1 to keep the cell, 0 to leave it out, a negative value to abort
 * (the constructor then fails with FLAPFE_ECALLBACK).
 */
typedef int (*flapfe_cell_fn)(size_t i, size_t j, double x0, double x1,
                              double y0, double y1, void *user);

/**
 * Node predicate: return 1 to select node `node` at (x, y), 0 not to,
 * negative to abort with FLAPFE_ECALLBACK.
 */
typedef int (*flapfe_node_fn)(size_t node, double x, double y, void *user);

/**
 * Tensor-grid mesh from strictly increasing coordinates x[0..nx-1] and
 * y[0..ny-1] (nx, ny >= 2; spacing may vary). Cell (i, j), 0 <= i < nx-1,
 * 0 <= j < ny-1, spans [x[i], x[i+1]] x [y[j], y[j+1]]; it is present when
 * mask == NULL or mask[i + j*(nx-1)] != 0. mask_len is the mask's length, which
 * must be the cell count (nx-1)(ny-1) (0 with mask NULL): x and y are grid
 * lines, the mask is per cell, and a mask of any other size is refused. Nodes
 * touched by no present cell are dropped. Elements are numbered by cell, i
 * fastest; nodes by grid point, x index fastest, after dropping unused ones.
 */
FLAPFE_API int flapfe_mesh_create_grid(const double *x, size_t nx,
                                       const double *y, size_t ny,
                                       const unsigned char *mask, size_t mask_len,
                                       flapfe_mesh **out);

/** As flapfe_mesh_create_grid, with the cells chosen by a predicate. */
FLAPFE_API int flapfe_mesh_create_grid_where(const double *x, size_t nx,
                                             const double *y, size_t ny,
                                             flapfe_cell_fn keep, void *user,
                                             flapfe_mesh **out);

/**
 * Mesh from explicit nodes xy[2*k], xy[2*k+1] (k < n_nodes) and 4-node
 * connectivity conn[4*e .. 4*e+3] (e < n_elements, 0-based node indices, any
 * corner order). Refused with FLAPFE_EMESH when an element is not an
 * axis-aligned rectangle of positive area, two nodes coincide, a node is used
 * by no element, an element edge carries a node of another element inside it
 * (hanging node), elements overlap, or an index is out of range.
 */
FLAPFE_API int flapfe_mesh_create(const double *xy, size_t n_nodes,
                                  const size_t *conn, size_t n_elements,
                                  flapfe_mesh **out);

/** Frees a mesh; NULL is accepted. */
FLAPFE_API void flapfe_mesh_free(flapfe_mesh *mesh);

/** Number of nodes (0 for NULL). */
FLAPFE_API size_t flapfe_mesh_node_count(const flapfe_mesh *mesh);
/** Number of elements (0 for NULL). */
FLAPFE_API size_t flapfe_mesh_element_count(const flapfe_mesh *mesh);
/** Coordinates of node `node` into xy[2]. */
FLAPFE_API int flapfe_mesh_node_xy(const flapfe_mesh *mesh, size_t node,
                                   double xy[2]);
/** Corner nodes of element `elem`, in normalised order, into nodes[4]. */
FLAPFE_API int flapfe_mesh_element_nodes(const flapfe_mesh *mesh, size_t elem,
                                         size_t nodes[4]);
/** Bounding box {xmin, xmax, ymin, ymax} into bbox[4]. */
FLAPFE_API int flapfe_mesh_bbox(const flapfe_mesh *mesh, double bbox[4]);

/**
 * Section of element `elem` (or FLAPFE_ALL_ELEMENTS): one layer of `mat`,
 * thickness h > 0 [m], mid-plane at z = offset [m] (0 for an ordinary plate;
 * nonzero gives membrane-bending coupling). The material's data are copied.
 */
FLAPFE_API int flapfe_mesh_set_section(flapfe_mesh *mesh, size_t elem,
                                       const flapfe_material *mat, double h,
                                       double offset);

/**
 * Reads back the section of `elem`: thickness, offset and mass per area
 * (any output may be NULL). FLAPFE_ESTATE if the element has no section yet.
 */
FLAPFE_API int flapfe_mesh_element_section(const flapfe_mesh *mesh,
                                           size_t elem, double *h,
                                           double *offset, double *rho_h);

/**
 * Nodes on the line x = value (axis FLAPFE_AXIS_X) or y = value (FLAPFE_AXIS_Y)
 * within |coordinate - value| <= tol. Writes up to `cap` indices to idx (idx
 * may be NULL with cap 0 to count only) and the total found to *count.
 */
FLAPFE_API int flapfe_mesh_find_nodes_on_line(const flapfe_mesh *mesh,
                                              flapfe_axis axis, double value,
                                              double tol, size_t *idx,
                                              size_t cap, size_t *count);

/** Nodes selected by a predicate; same output rules as ..._on_line. */
FLAPFE_API int flapfe_mesh_find_nodes_where(const flapfe_mesh *mesh,
                                            flapfe_node_fn pred, void *user,
                                            size_t *idx, size_t cap,
                                            size_t *count);

/** Clamps (fixes all six DOFs of) the given nodes. Idempotent per node. */
FLAPFE_API int flapfe_mesh_clamp_nodes(flapfe_mesh *mesh, const size_t *idx,
                                       size_t n);

/**
 * Clamps every node on a coordinate line (see ..._find_nodes_on_line) and
 * writes how many nodes lie on it to *n_found (may be NULL). A line that
 * holds no node is refused with FLAPFE_EINVAL: it is almost surely a mistake.
 */
FLAPFE_API int flapfe_mesh_clamp_line(flapfe_mesh *mesh, flapfe_axis axis,
                                      double value, double tol,
                                      size_t *n_found);

/** Number of clamped nodes (0 for NULL). */
FLAPFE_API size_t flapfe_mesh_clamped_count(const flapfe_mesh *mesh);
/** Whether node `node` is clamped, into *clamped (0 or 1). */
FLAPFE_API int flapfe_mesh_node_clamped(const flapfe_mesh *mesh, size_t node,
                                        int *clamped);

#ifdef __cplusplus
}
#endif

#endif /* FLAPFE_MESH_H */
