/**
 * @file
 * flapfe/planform.h - wings from outlines: a planform given as points, its
 * material regions (polygons, or polylines with a width: spars, veins,
 * ribs), meshed as a masked tensor grid of BFS rectangles; and the wing grid
 * itself (the data of a wing file, flapfe/wing.h) with its writer, so a host
 * can save what it built and read it back bit for bit.
 *
 * Units: SI (m). The grid: x spanwise, y chordwise, as in the wing files.
 *
 * Meshing (flapfe_planform_grid): grid lines are the outline's bounding box
 * plus, with snapping on, every region edge that runs along x or y (polygon
 * edges with equal end coordinates, the long sides and butt ends of a
 * polyline's axis-aligned segments) inside the box; each interval between
 * two such lines is cut into ceil(length / h) equal cells (h = hx or hy), at
 * least one, so a straight spar is resolved exactly; a region's
 * cells_across raises the cells across its extent to at least that. A cell
 * is present when its centroid lies inside the outline (even-odd rule) and
 * takes the code of the last region containing its centroid (later wins),
 * else the outline's base code. BFS elements need axis-aligned rectangles,
 * so a curved outline becomes a staircase: the report says how much area it
 * gains (cells outside the outline) and loses (outline not covered), by
 * exact clipping of the outline against every cell.
 */
#ifndef FLAPFE_PLANFORM_H
#define FLAPFE_PLANFORM_H

#include <stddef.h>

#include "flapfe/export.h"
#include "flapfe/mesh.h"
#include "flapfe/wing.h"

#ifdef __cplusplus
extern "C" {
#endif

/** A wing grid: nx x ny cells between lines x[0..nx], y[0..ny] (strictly
 * increasing); cells[i + nx j] is the code of the cell [x_i, x_i+1] x
 * [y_j, y_j+1], '.' for none. The data of a wing file. */
typedef struct flapfe_wing_grid {
  size_t nx;   /**< cells along x */
  size_t ny;   /**< cells along y */
  double *x;   /**< nx + 1 grid lines along x [m] */
  double *y;   /**< ny + 1 grid lines along y [m] */
  char *cells; /**< nx ny cell codes, '.' for none */
} flapfe_wing_grid;

/** Frees a grid made by the library (flapfe_planform_grid); NULL accepted. */
FLAPFE_API void flapfe_wing_grid_free(flapfe_wing_grid *grid);

/**
 * The mesh of a grid, every cell refined r x r (1..64), sections from map
 * (every code used must be bound), the root line x = x[0] clamped if
 * clamp_root. The same path as reading the grid's wing file.
 */
FLAPFE_API int flapfe_wing_grid_mesh(const flapfe_wing_grid *grid, unsigned refine,
                                     const flapfe_wing_material *map, size_t n_map,
                                     int clamp_root, flapfe_mesh **out);

/**
 * Writes the grid as a wing file (flapfe/wing.h's format) into buf[0 .. cap-1]
 * with a terminating NUL; *len receives the text's length (without the NUL)
 * also when cap is too small (then FLAPFE_ERANGE; call with buf NULL, cap 0
 * to size it). Numbers are written with 17 significant digits, so reading
 * the file gives the same doubles. For every map entry whose material is
 * isotropic a "#! material" line (names[k] or "m<code>" as its name; names
 * may be NULL) makes the file self-contained; "#! clamp x0" if clamp_root.
 */
FLAPFE_API int flapfe_wing_grid_format(const flapfe_wing_grid *grid,
                                       const flapfe_wing_material *map, size_t n_map,
                                       const char *const *names, int clamp_root, char *buf,
                                       size_t cap, size_t *len);

/** As flapfe_wing_grid_format, into the file `path` (FLAPFE_EIO on failure). */
FLAPFE_API int flapfe_wing_grid_write(const flapfe_wing_grid *grid,
                                      const flapfe_wing_material *map, size_t n_map,
                                      const char *const *names, int clamp_root,
                                      const char *path);

/** Opaque planform: an outline and its regions. */
typedef struct flapfe_planform flapfe_planform;

/**
 * A planform from its outline: n >= 3 points xy[2k], xy[2k+1], a closed
 * polygon in either orientation (a repeated first point at the end is
 * dropped), simple (no two edges cross). base_code: the code of cells in no
 * region.
 */
FLAPFE_API int flapfe_planform_create(const double *xy, size_t n, char base_code,
                                      flapfe_planform **out);

/** Frees a planform; NULL is accepted. */
FLAPFE_API void flapfe_planform_free(flapfe_planform *pf);

/** A material region. */
typedef struct flapfe_region {
  size_t struct_size;    /**< sizeof(flapfe_region) */
  const double *xy;      /**< points, copied */
  size_t n;              /**< polygon: n >= 3; polyline: n >= 2 */
  double width;          /**< 0: a closed polygon; > 0: a polyline, each segment a
                              rectangle of this width with butt ends [m] */
  char code;             /**< its cells' code (not '.' or '#') */
  unsigned cells_across; /**< at least this many cells across its extent (1) */
} flapfe_region;

/** Adds a region; regions added later win where they overlap. */
FLAPFE_API int flapfe_planform_add_region(flapfe_planform *pf, const flapfe_region *region);

/** How to grid. Initialise with FLAPFE_PLANFORM_GRID_OPTIONS_INIT. */
typedef struct flapfe_planform_grid_options {
  size_t struct_size; /**< sizeof(flapfe_planform_grid_options) */
  double hx; /**< cell sizes [m]; 0: from nx, ny */
  double hy; /**< cell sizes [m]; 0: from nx, ny */
  size_t nx;          /**< cell count across the bounding box along x when hx is 0
                           (h = extent / count; snapped lines can add cells) */
  size_t ny;          /**< the same along y */
  int snap;           /**< snap grid lines to axis-aligned region edges (1) */
} flapfe_planform_grid_options;

/** flapfe_planform_grid_options with its defaults (the values in its fields' comments). */
#define FLAPFE_PLANFORM_GRID_OPTIONS_INIT \
  {sizeof(flapfe_planform_grid_options), 0.0, 0.0, 20u, 10u, 1}

/** Writes the defaults into the first min(size, sizeof *opts) bytes. */
FLAPFE_API void flapfe_planform_grid_options_init(flapfe_planform_grid_options *opts,
                                                  size_t size);

/** What the gridding made. */
typedef struct flapfe_planform_report {
  size_t nx; /**< grid cells */
  size_t ny; /**< grid cells */
  size_t cells;            /**< present cells */
  size_t n_codes;          /**< distinct codes present */
  char codes[16];          /**< in order of first appearance */
  size_t code_cells[16];   /**< cells of each */
  double outline_area;     /**< the planform's area [m^2] */
  double grid_area;        /**< the present cells' area [m^2] */
  double gained;           /**< present cells' area outside the outline [m^2] */
  double lost;             /**< outline area in no present cell [m^2] */
} flapfe_planform_report;

/**
 * Grids the planform (the algorithm above) into a new grid (free with
 * flapfe_wing_grid_free); report may be NULL. FLAPFE_EINVAL for options out
 * of range or a grid over 4e6 cells.
 */
FLAPFE_API int flapfe_planform_grid(const flapfe_planform *pf,
                                    const flapfe_planform_grid_options *opts,
                                    flapfe_wing_grid **out, flapfe_planform_report *report);

#ifdef __cplusplus
}
#endif

#endif /* FLAPFE_PLANFORM_H */
