/**
 * @file
 * flapfe/gmsh.h - wing meshes from Gmsh: MSH 2.2 and 4.1 ASCII files
 * (Gmsh's reference manual, "MSH file format"), quadrangles only.
 *
 * What is read: $MeshFormat (2.2 or 4.1, ASCII; binary is refused),
 * $PhysicalNames, $Entities (4.1), $Nodes and $Elements; other sections are
 * skipped. Node and element tags may be sparse or dense. The wing is the set
 * of 4-node quadrangles (type 3), which must lie in the plane z = 0 and be
 * axis-aligned rectangles (BFS elements); coordinates that differ by less
 * than 1e-9 of the mesh's extent are taken as one grid line, so the round-off
 * of a mesher does not break alignment. Lines (type 1) and points (type 15)
 * only carry physical groups. Refused, with the element's tag in the
 * message: triangles left by an incomplete recombination, other element
 * types, quadrangles that are not axis-aligned rectangles, hanging nodes
 * (flapfe_mesh_create's checks), an element in two physical surfaces.
 * Malformed files (truncated, wrong counts, non-finite numbers, duplicate or
 * unknown tags) give FLAPFE_EPARSE with the line.
 *
 * Physical groups: surfaces become named sections (the host binds a material
 * and thickness to each name, flapfe_gmsh_mesh), curves and points named
 * node sets (clamps). An unnamed group is called "#<tag>".
 */
#ifndef FLAPFE_GMSH_H
#define FLAPFE_GMSH_H

#include <stddef.h>

#include "flapfe/export.h"
#include "flapfe/material.h"
#include "flapfe/mesh.h"

#ifdef __cplusplus
extern "C" {
#endif

/** A parsed Gmsh file. */
typedef struct flapfe_gmsh flapfe_gmsh;

/** Parses MSH text[0 .. len-1]. */
FLAPFE_API int flapfe_gmsh_parse(const char *text, size_t len, flapfe_gmsh **out);

/** As flapfe_gmsh_parse, from the file `path` (FLAPFE_EIO if unreadable). */
FLAPFE_API int flapfe_gmsh_read(const char *path, flapfe_gmsh **out);

/** Frees a parsed file; NULL is accepted. */
FLAPFE_API void flapfe_gmsh_free(flapfe_gmsh *g);

/** The file's format version (2.2 or 4.1). */
FLAPFE_API double flapfe_gmsh_version(const flapfe_gmsh *g);

/** Quadrangles: the mesh's elements, in file order. */
FLAPFE_API size_t flapfe_gmsh_element_count(const flapfe_gmsh *g);
/** The nodes the quadrangles use. */
FLAPFE_API size_t flapfe_gmsh_node_count(const flapfe_gmsh *g);

/** Physical groups. */
FLAPFE_API size_t flapfe_gmsh_group_count(const flapfe_gmsh *g);

/** Group i: its name (owned by g), dimension (0 point, 1 curve, 2 surface)
 * and size (elements for a surface, nodes otherwise); outputs may be NULL. */
FLAPFE_API int flapfe_gmsh_group(const flapfe_gmsh *g, size_t i, const char **name, int *dim,
                                 size_t *size);

/** The Gmsh tag of mesh element e (the numbering of flapfe_gmsh_mesh:
 * elements in file order). */
FLAPFE_API int flapfe_gmsh_element_tag(const flapfe_gmsh *g, size_t e, size_t *tag);
/** The Gmsh tag of mesh node k (the numbering of flapfe_gmsh_mesh: nodes by
 * ascending tag). */
FLAPFE_API int flapfe_gmsh_node_tag(const flapfe_gmsh *g, size_t k, size_t *tag);

/** A section bound to a physical surface. */
typedef struct flapfe_gmsh_section {
  const char *group;               /**< the physical surface's name */
  const flapfe_material *material; /**< borrowed: copied into the mesh */
  double thickness;                /**< [m], > 0 */
  double offset;                   /**< mid-plane offset [m] (flapfe_mesh_set_section) */
} flapfe_gmsh_section;

/**
 * The mesh: every quadrangle, each with the section bound to its physical
 * surface (every element must be in a bound surface: an unbound one is
 * named with its element's tag), and the nodes of the groups named in
 * clamps (n_clamps names of curve or point groups) clamped. Fails with
 * FLAPFE_EINVAL naming an unknown or wrongly-dimensioned group.
 */
FLAPFE_API int flapfe_gmsh_mesh(const flapfe_gmsh *g, const flapfe_gmsh_section *sections,
                                size_t n_sections, const char *const *clamps, size_t n_clamps,
                                flapfe_mesh **out);

/**
 * Writes a mesh as an MSH 2.2 ASCII file Gmsh opens: its nodes (tags 1..n in
 * the mesh's order, 17 significant digits), its elements as quadrangles
 * (tags 1..ne), each distinct section a physical surface named names[k]
 * (k: the section's index in order of first use by the elements; names may
 * be NULL: "section_<k>"), and the clamped nodes a physical point group
 * "clamped". Reading the file back and binding the same sections by those
 * names and clamping "clamped" gives the same mesh, bit for bit.
 * n_sections (with names) must be the mesh's section count (see
 * flapfe_gmsh_section_count).
 */
FLAPFE_API int flapfe_gmsh_write(const flapfe_mesh *mesh, const char *const *names,
                                 size_t n_names, const char *path);

/** Distinct sections of a mesh's elements, in order of first use (the
 * physical surfaces flapfe_gmsh_write makes); *first (may be NULL, cap
 * entries) receives an element of each. */
FLAPFE_API int flapfe_gmsh_section_count(const flapfe_mesh *mesh, size_t *count, size_t *first,
                                         size_t cap);

#ifdef __cplusplus
}
#endif

#endif /* FLAPFE_GMSH_H */
